// Forward simulation of the MuJoCo reference model; see reference_simulation.hpp.
#include "pkmdyn/reference_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "pkmdyn/reference_mujoco.hpp"

namespace pkmdyn::reference {
namespace {

Eigen::Matrix3d row_major(const std::array<double, 9>& R) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
}

std::mutex& load_mutex() {
  static std::mutex m;  // mj_loadXML keeps a global "last model"
  return m;
}

mjModel* load(const std::string& xml) {
  const char* name = "pkmdyn_simulation.xml";
  auto vfs = std::make_unique<mjVFS>();  // large struct: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory MJCF file");
  const int id = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[id], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    std::lock_guard<std::mutex> lock(load_mutex());
    m = mj_loadXML(name, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo could not compile the simulation model: ") + error);
  return m;
}

void check_options(const simulation_options& o) {
  if (!(o.timestep > 0)) throw std::invalid_argument("reference_simulation: timestep must be positive");
  // MuJoCo would silently raise a shorter time constant to 2 timesteps (refsafe).
  if (!(o.solref[0] >= 2 * o.timestep) || !(o.solref[1] > 0))
    throw std::invalid_argument("reference_simulation: solref needs a time constant of at least 2 timesteps and a "
                                "positive damping ratio");
  for (int k = 0; k < 2; ++k)
    if (!(o.solimp[k] >= mjMINIMP && o.solimp[k] <= mjMAXIMP))
      throw std::invalid_argument("reference_simulation: solimp dmin and dmax must lie in [0.0001, 0.9999]");
  if (o.solver_iterations < 1) throw std::invalid_argument("reference_simulation: solver_iterations must be >= 1");
}

}  // namespace

reference_simulation::reference_simulation(const mechanism_description& mech, const mechanism_state& initial,
                                           const simulation_options& options)
    : mech_(mech), initial_(initial), options_(options) {
  check_options(options_);
  if (initial.legs.size() != mech.legs.size())
    throw std::invalid_argument("reference_simulation: the initial state has " + std::to_string(initial.legs.size()) +
                                " legs, the mechanism " + std::to_string(mech.legs.size()));
  // Assembled at the initial configuration, so the connect anchors close the loops there.
  assembled_pose pose;
  for (const auto& l : initial.legs) pose.q.push_back(l.q);
  pose.R = initial.platform.R;
  pose.p = initial.platform.p;
  mjcf_ = build_mjcf(mech_, pose);  // checks the supported class
  model_ = load(mjcf_);

  // Options on the compiled model (the MJCF keeps the reference's defaults).
  mjModel* m = model_;
  m->opt.timestep = options_.timestep;
  m->opt.integrator = options_.integrator == integrator_kind::rk4 ? mjINT_RK4 : mjINT_EULER;
  m->opt.tolerance = options_.solver_tolerance;
  m->opt.iterations = options_.solver_iterations;
  m->opt.enableflags &= ~mjENBL_ENERGY;  // not needed here: saves two passes a step
  m->opt.disableflags |= mjDSBL_CONTACT;
  for (int e = 0; e < m->neq; ++e) {
    for (int k = 0; k < mjNREF; ++k) m->eq_solref[mjNREF * e + k] = options_.solref[static_cast<std::size_t>(k)];
    for (int k = 0; k < mjNIMP; ++k) m->eq_solimp[mjNIMP * e + k] = options_.solimp[static_cast<std::size_t>(k)];
  }
  data_ = mj_makeData(m);
  if (!data_) throw std::runtime_error("MuJoCo could not allocate mjData for the simulation model");

  auto find = [&](int type, const std::string& n) {
    const int id = mj_name2id(m, type, n.c_str());
    if (id < 0) throw std::logic_error("simulation model lacks " + n);
    return id;
  };
  for (std::size_t i = 0; i < mech_.legs.size(); ++i) {
    const std::string li = "leg" + std::to_string(i + 1);
    std::array<int, 3> qpos{}, dof{};
    for (std::size_t j = 0; j < 3; ++j) {
      const int jnt = find(mjOBJ_JOINT, li + "_joint" + std::to_string(j + 1));
      qpos[j] = m->jnt_qposadr[jnt];
      dof[j] = m->jnt_dofadr[jnt];
      if (mech_.legs[i].joints[j].active) active_dof_.push_back(dof[j]);
    }
    leg_qpos_.push_back(qpos);
    leg_dof_.push_back(dof);
    tip_site_.push_back(find(mjOBJ_SITE, li + "_tip"));
    vertex_site_.push_back(find(mjOBJ_SITE, "vertex" + std::to_string(i + 1)));
  }
  if (active_dof_.size() != 6) throw std::logic_error("simulation model: not six active joints");
  platform_body_ = find(mjOBJ_BODY, "platform");
  const int free = find(mjOBJ_JOINT, "platform_free");
  platform_qpos_ = m->jnt_qposadr[free];
  platform_dof_ = m->jnt_dofadr[free];
  set_initial();
}

reference_simulation::~reference_simulation() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void reference_simulation::set_initial() {
  mjData* d = data_;
  mj_resetData(model_, d);
  for (std::size_t i = 0; i < initial_.legs.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      d->qpos[leg_qpos_[i][j]] = initial_.legs[i].q[j];
      d->qvel[leg_dof_[i][j]] = initial_.legs[i].qd[j];
    }
  }
  const auto& ps = initial_.platform;
  const Eigen::Matrix3d R = row_major(ps.R);
  Eigen::Quaterniond quat(R);
  quat.normalize();
  // Free joint: qvel = [velocity of the body origin in B, angular velocity in the body frame P].
  const Eigen::Vector3d omega_p = R.transpose() * Eigen::Vector3d(ps.omega[0], ps.omega[1], ps.omega[2]);
  for (int k = 0; k < 3; ++k) {
    d->qpos[platform_qpos_ + k] = ps.p[static_cast<std::size_t>(k)];
    d->qvel[platform_dof_ + k] = ps.v[static_cast<std::size_t>(k)];
    d->qvel[platform_dof_ + 3 + k] = omega_p[k];
  }
  d->qpos[platform_qpos_ + 3] = quat.w();
  d->qpos[platform_qpos_ + 4] = quat.x();
  d->qpos[platform_qpos_ + 5] = quat.y();
  d->qpos[platform_qpos_ + 6] = quat.z();
  d->time = 0.0;
  mj_forward(model_, d);  // consistent derived quantities; warm start for the first step
}

void reference_simulation::reset() { set_initial(); }

void reference_simulation::check_warnings() {
  const mjData* d = data_;
  for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    if (d->warning[w].number > 0) {
      throw std::runtime_error("reference_simulation: MuJoCo reported a bad " +
                               std::string(w == mjWARN_BADQPOS ? "qpos" : w == mjWARN_BADQVEL ? "qvel" : "qacc") +
                               " near t = " + std::to_string(d->time) + " s and reset the state");
    }
  }
}

void reference_simulation::step(const Eigen::Matrix<double, 6, 1>& lambda) {
  mjData* d = data_;
  mju_zero(d->qfrc_applied, model_->nv);
  for (int k = 0; k < 6; ++k) d->qfrc_applied[active_dof_[static_cast<std::size_t>(k)]] = lambda[k];
  mj_step(model_, d);
  check_warnings();
}

std::vector<simulation_sample> reference_simulation::run(double duration, const force_law& force, int record_every) {
  if (record_every < 1) throw std::invalid_argument("reference_simulation::run: record_every must be >= 1");
  const double h = options_.timestep;
  const long steps = static_cast<long>(std::ceil(duration / h - 1e-9));
  std::vector<simulation_sample> out;
  out.push_back(sample());
  for (long s = 1; s <= steps; ++s) {
    step(force(time() + 0.5 * h));
    if (s % record_every == 0 || s == steps) out.push_back(sample());
  }
  return out;
}

double reference_simulation::time() const { return data_->time; }

simulation_sample reference_simulation::sample() {
  mjData* d = data_;
  mj_kinematics(model_, d);  // after mj_step, xpos still belongs to the step's start
  simulation_sample s;
  s.t = d->time;
  s.p = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * platform_body_);
  s.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * platform_body_);
  for (std::size_t i = 0; i < tip_site_.size(); ++i) {
    const Eigen::Map<const Eigen::Vector3d> tip(d->site_xpos + 3 * tip_site_[i]);
    const Eigen::Map<const Eigen::Vector3d> vertex(d->site_xpos + 3 * vertex_site_[i]);
    s.loop_violation = std::max(s.loop_violation, (tip - vertex).norm());
  }
  return s;
}

mechanism_state reference_simulation::state() {
  const mjData* d = data_;
  mechanism_state s;
  s.legs.resize(mech_.legs.size());
  for (std::size_t i = 0; i < s.legs.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      s.legs[i].q[j] = d->qpos[leg_qpos_[i][j]];
      s.legs[i].qd[j] = d->qvel[leg_dof_[i][j]];
      s.legs[i].qdd[j] = d->qacc[leg_dof_[i][j]];
    }
  }
  const mjtNum* qp = d->qpos + platform_qpos_;
  const Eigen::Matrix3d R = Eigen::Quaterniond(qp[3], qp[4], qp[5], qp[6]).normalized().toRotationMatrix();
  const Eigen::Map<const Eigen::Vector3d> w_p(d->qvel + platform_dof_ + 3), wd_p(d->qacc + platform_dof_ + 3);
  // d/dt (R omega_P) = R omegadot_P: the omega x omega term vanishes.
  const Eigen::Vector3d w = R * w_p, wd = R * wd_p;
  auto& ps = s.platform;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) ps.R[static_cast<std::size_t>(3 * r + c)] = R(r, c);
  for (std::size_t k = 0; k < 3; ++k) {
    ps.p[k] = qp[k];
    ps.v[k] = d->qvel[platform_dof_ + static_cast<int>(k)];
    ps.vdot[k] = d->qacc[platform_dof_ + static_cast<int>(k)];
    ps.omega[k] = w[static_cast<Eigen::Index>(k)];
    ps.omegadot[k] = wd[static_cast<Eigen::Index>(k)];
  }
  return s;
}

}  // namespace pkmdyn::reference
