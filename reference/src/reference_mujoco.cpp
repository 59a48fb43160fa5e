// MuJoCo reference for the inverse dynamics (see reference_mujoco.hpp).
#include "pkmdyn/reference_mujoco.hpp"

#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "branch_rules.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::reference {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double pi = 3.14159265358979323846;

// A rigid transform: x_parent = R x_child + t.
struct frame {
  Matrix3d R = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
  frame operator*(const frame& o) const { return {R * o.R, R * o.t + t}; }
};

// cos and sin, exact at multiples of pi/2 when the description says the angle
// is one (so that alpha = pi gives z_3 = -z_2 exactly, as the spec intends).
void cos_sin(const angle& a, double& c, double& s) {
  const double exact_value = pi * static_cast<double>(a.pi_num) / static_cast<double>(a.pi_den);
  if (a.exact && a.pi_den != 0 && std::abs(exact_value - a.value) < 1e-12 &&
      (2 * a.pi_num) % a.pi_den == 0) {
    const long k = (((2 * a.pi_num) / a.pi_den) % 4 + 4) % 4;  // angle = k pi/2
    static const double cs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    c = cs[k][0];
    s = cs[k][1];
    return;
  }
  c = std::cos(a.value);
  s = std::sin(a.value);
}

frame rot_z(double c, double s) {
  frame f;
  f.R << c, -s, 0, s, c, 0, 0, 0, 1;
  return f;
}
frame rot_x(double c, double s) {
  frame f;
  f.R << 1, 0, 0, 0, c, -s, 0, s, c;
  return f;
}
frame trans(double x, double y, double z) {
  frame f;
  f.t = Vector3d(x, y, z);
  return f;
}

// Fixed part of the KK transform, Rz(gamma) Tz(b) Rx(alpha) Tx(d).
frame kk_fixed(const joint_description& j) {
  double cg, sg, ca, sa;
  cos_sin(j.gamma, cg, sg);
  cos_sin(j.alpha, ca, sa);
  return rot_z(cg, sg) * trans(0, 0, j.b) * rot_x(ca, sa) * trans(j.d, 0, 0);
}

// Rz(theta) Tz(r) with the joint variable q in place of theta or r.
frame kk_joint(const joint_description& j, double q) {
  if (j.type == joint_type::revolute) return rot_z(std::cos(q), std::sin(q)) * trans(0, 0, j.r);
  double ct, st;
  cos_sin(j.theta, ct, st);
  return rot_z(ct, st) * trans(0, 0, q);
}

// The body frame of MuJoCo at the reference value q_ref: the KK frame itself.
// Rz and Tz commute, so a hinge about z at the origin of F Tz(r) Rz(q_ref)
// reproduces F Rz(q) Tz(r); a slide along z of F Rz(theta) Tz(r_ref)
// reproduces F Rz(theta) Tz(r).
frame body_frame(const joint_description& j, double q_ref) { return kk_fixed(j) * kk_joint(j, q_ref); }

void check_supported(const mechanism_description& mech) {
  const std::string where = mech.source.empty() ? mech.name : mech.source;
  auto fail = [&](const std::string& why) {
    throw input_error(where + ": mechanism outside the supported class of the MuJoCo reference: " + why);
  };
  if (mech.legs.empty()) fail("no legs");
  if (mech.vertices.size() != mech.legs.size()) fail("the vertex count differs from the leg count");
  std::size_t active = 0;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const auto& leg = mech.legs[i];
    if (leg.joints.size() != 3) fail("leg " + std::to_string(i + 1) + " does not have exactly three joints");
    if (leg.bodies.size() != 3) fail("leg " + std::to_string(i + 1) + " does not have one body per joint");
    if (leg.bodies[2].massless())
      fail("leg " + std::to_string(i + 1) + ": its last body is massless (MuJoCo needs a mass on a moving leaf body)");
    active += leg.active_count();
  }
  if (active != 6) fail(std::to_string(active) + " active joints instead of six");
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

// Numbers in the MJCF round-trip exactly.
struct xml_writer {
  std::ostringstream os;
  xml_writer() { os << std::setprecision(17); }
  void vec(const Vector3d& v) { os << v[0] << ' ' << v[1] << ' ' << v[2]; }
  void quat(const Matrix3d& R) {
    Eigen::Quaterniond q(R);
    q.normalize();
    os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  }
};

// <inertial> of a body whose parameters are about its frame origin: MuJoCo
// wants the centre of mass and the principal inertia about it. The principal
// axes are computed here in double rather than by MuJoCo's compiler
// (fullinertia), whose 3x3 eigensolver stops at an absolute tolerance.
void write_inertial(xml_writer& w, const body_description& b, const std::string& indent) {
  const Matrix3d J = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.J.data());
  const Vector3d s = Vector3d(b.ms[0], b.ms[1], b.ms[2]) / b.m;
  Matrix3d Jc = J - b.m * (s.squaredNorm() * Matrix3d::Identity() - s * s.transpose());
  Jc = 0.5 * (Jc + Jc.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(Jc);
  Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  w.os << indent << "<inertial pos=\"";
  w.vec(s);
  w.os << "\" quat=\"";
  w.quat(axes);
  w.os << "\" mass=\"" << b.m << "\" diaginertia=\"";
  w.vec(eig.eigenvalues());
  w.os << "\"/>\n";
}

Matrix3d row_major(const std::array<double, 9>& R) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * pi);
  return a <= -pi ? a + 2 * pi : a;
}

std::mutex& mujoco_load_mutex() {
  static std::mutex m;  // mj_loadXML keeps a global "last model"
  return m;
}

}  // namespace

std::optional<assembled_pose> assemble(const mechanism_description& mech, const std::array<double, 6>& pose) {
  mujoco_reference open(mech, std::nullopt);
  pose_coordinates c;
  for (int k = 0; k < 6; ++k) c.x[k] = pose[k];
  const platform_state ps = platform_state_from_coordinates(c);
  open.set_platform(ps);
  assembled_pose out;
  out.R = ps.R;
  out.p = ps.p;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const Vector3d target = Eigen::Map<const Vector3d>(open.data_->site_xpos + 3 * open.vertex_site_[i]);
    const auto q = open.solve_leg(i, target);
    if (!q) return std::nullopt;
    out.q.push_back(*q);
  }
  return out;
}

std::string build_mjcf(const mechanism_description& mech, const std::optional<assembled_pose>& pose) {
  check_supported(mech);
  if (pose && pose->q.size() != mech.legs.size())
    throw std::invalid_argument("build_mjcf: the assembled pose has " + std::to_string(pose->q.size()) +
                                " legs, the mechanism " + std::to_string(mech.legs.size()));
  xml_writer w;
  auto& os = w.os;
  os << "<mujoco model=\"" << xml_escape(mech.name.empty() ? "pkmdyn" : mech.name) << "\">\n";
  os << "  <!-- written by pkmdyn::reference::build_mjcf: KK frames as body frames, "
        "inertia from the description -->\n";
  os << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  os << "  <option gravity=\"" << mech.gravity[0] << ' ' << mech.gravity[1] << ' ' << mech.gravity[2]
     << "\" timestep=\"0.001\">\n";
  os << "    <flag contact=\"disable\" energy=\"enable\"/>\n";
  os << "  </option>\n";
  os << "  <worldbody>\n";
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const auto& leg = mech.legs[i];
    const std::string li = "leg" + std::to_string(i + 1);
    std::string indent = "    ";
    // KK frames of the leg at the pose (B), the frame of the last body written,
    // and the joints of massless bodies waiting for the next body.
    std::array<frame, 3> F;
    frame parent, T;
    std::vector<std::size_t> pending;
    int open_bodies = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      const double q_ref = pose ? pose->q[i][j] : 0.0;
      F[j] = T = T * body_frame(leg.joints[j], q_ref);
      pending.push_back(j);
      if (leg.bodies[j].massless()) continue;
      const frame local{parent.R.transpose() * F[j].R, parent.R.transpose() * (F[j].t - parent.t)};
      os << indent << "<body name=\"" << li << "_link" << j + 1 << "\" pos=\"";
      w.vec(local.t);
      os << "\" quat=\"";
      w.quat(local.R);
      os << "\">\n";
      const std::string inner = indent + "  ";
      for (std::size_t k : pending) {
        // Joint k's axis (z of frame k) and a point on it, in this body's frame at the pose.
        const auto& jd = leg.joints[k];
        const Vector3d axis = F[j].R.transpose() * F[k].R.col(2);
        const Vector3d at = F[j].R.transpose() * (F[k].t - F[j].t);
        os << inner << "<joint name=\"" << li << "_joint" << k + 1 << "\" type=\""
           << (jd.type == joint_type::revolute ? "hinge" : "slide") << "\" pos=\"";
        w.vec(k == j ? Vector3d::Zero() : at);
        os << "\" axis=\"";
        w.vec(k == j ? Vector3d::UnitZ() : axis);
        os << "\" ref=\"" << (pose ? pose->q[i][k] : 0.0)
           << "\" damping=\"0\" armature=\"0\" frictionloss=\"0\" stiffness=\"0\"";
        if (jd.range) os << " limited=\"true\" range=\"" << (*jd.range)[0] << ' ' << (*jd.range)[1] << "\"";
        os << "/>\n";
      }
      pending.clear();
      write_inertial(w, leg.bodies[j], inner);
      if (j == 2) {
        os << inner << "<site name=\"" << li << "_tip\" pos=\"";
        w.vec(Vector3d(leg.tip[0], leg.tip[1], leg.tip[2]));
        os << "\"/>\n";
      }
      indent = inner;
      parent = F[j];
      ++open_bodies;
    }
    for (; open_bodies > 0; --open_bodies) {
      indent.resize(indent.size() - 2);
      os << indent << "</body>\n";
    }
  }
  {
    const Matrix3d R = pose ? row_major(pose->R) : Matrix3d::Identity();
    const Vector3d p = pose ? Vector3d(pose->p[0], pose->p[1], pose->p[2]) : Vector3d::Zero();
    os << "    <body name=\"platform\" pos=\"";
    w.vec(p);
    os << "\" quat=\"";
    w.quat(R);
    os << "\">\n";
    os << "      <freejoint name=\"platform_free\"/>\n";
    write_inertial(w, mech.platform, "      ");
    for (std::size_t i = 0; i < mech.vertices.size(); ++i) {
      os << "      <site name=\"vertex" << i + 1 << "\" pos=\"";
      w.vec(Vector3d(mech.vertices[i][0], mech.vertices[i][1], mech.vertices[i][2]));
      os << "\"/>\n";
    }
    os << "    </body>\n";
  }
  os << "  </worldbody>\n";
  if (pose) {
    // Spherical joints. MuJoCo derives the leg-side anchor from qpos0, which is
    // the assembled pose here.
    os << "  <equality>\n";
    for (std::size_t i = 0; i < mech.legs.size(); ++i) {
      os << "    <connect name=\"loop" << i + 1 << "\" body1=\"platform\" body2=\"leg" << i + 1
         << "_link3\" anchor=\"";
      w.vec(Vector3d(mech.vertices[i][0], mech.vertices[i][1], mech.vertices[i][2]));
      os << "\"/>\n";
    }
    os << "  </equality>\n";
  }
  os << "</mujoco>\n";
  return os.str();
}

mujoco_reference::mujoco_reference(const mechanism_description& mech)
    : mech_(mech) {
  check_supported(mech_);
  std::optional<assembled_pose> pose;
  if (mech_.home) pose = assemble(mech_, *mech_.home);
  compile(pose);
}

mujoco_reference::mujoco_reference(const mechanism_description& mech, const std::optional<assembled_pose>& pose)
    : mech_(mech) {
  check_supported(mech_);
  compile(pose);
}

mujoco_reference::~mujoco_reference() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void mujoco_reference::compile(const std::optional<assembled_pose>& pose) {
  mjcf_ = build_mjcf(mech_, pose);
  assembled_ = pose.has_value();
  {
    // Load from memory: a one-file virtual file system (the struct is large).
    const char* name = "pkmdyn_reference.xml";
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf_.size())) != 0)
      throw std::runtime_error("MuJoCo: cannot create the in-memory MJCF file");
    const int id = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[id], mjcf_.data(), mjcf_.size());
    char error[1024] = "";
    {
      std::lock_guard<std::mutex> lock(mujoco_load_mutex());
      model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
    }
    mj_deleteVFS(vfs.get());
    if (!model_) throw std::runtime_error(std::string("MuJoCo could not compile the reference model: ") + error);
  }
  data_ = mj_makeData(model_);
  if (!data_) throw std::runtime_error("MuJoCo could not allocate mjData for the reference model");

  auto find = [&](int type, const std::string& n) {
    const int id = mj_name2id(model_, type, n.c_str());
    if (id < 0) throw std::logic_error("reference model lacks " + n);
    return id;
  };
  leg_body_.assign(mech_.legs.size(), {});
  leg_qpos_.assign(mech_.legs.size(), {});
  leg_dof_.assign(mech_.legs.size(), {});
  for (std::size_t i = 0; i < mech_.legs.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      const std::string suffix = "leg" + std::to_string(i + 1) + "_";
      const int jnt = find(mjOBJ_JOINT, suffix + "joint" + std::to_string(j + 1));
      leg_body_[i][j] = model_->jnt_bodyid[jnt];
      leg_qpos_[i][j] = model_->jnt_qposadr[jnt];
      leg_dof_[i][j] = model_->jnt_dofadr[jnt];
    }
  }
  tip_site_.clear();
  vertex_site_.clear();
  for (std::size_t i = 0; i < mech_.legs.size(); ++i) {
    tip_site_.push_back(find(mjOBJ_SITE, "leg" + std::to_string(i + 1) + "_tip"));
    vertex_site_.push_back(find(mjOBJ_SITE, "vertex" + std::to_string(i + 1)));
  }
  platform_body_ = find(mjOBJ_BODY, "platform");
  const int free = find(mjOBJ_JOINT, "platform_free");
  platform_qpos_ = model_->jnt_qposadr[free];
  platform_dof_ = model_->jnt_dofadr[free];
  seed_.clear();
  if (pose) seed_ = pose->q;
  last_.assign(mech_.legs.size(), std::nullopt);
}

// The platform's qpos, qvel and qacc from its state, then MuJoCo's kinematics.
void mujoco_reference::set_platform(const platform_state& ps) {
  mjData* d = data_;
  const Matrix3d R = row_major(ps.R);
  Eigen::Quaterniond quat(R);
  quat.normalize();
  const Vector3d omega_p = R.transpose() * Vector3d(ps.omega[0], ps.omega[1], ps.omega[2]);
  // Free joint: qvel = [velocity of the body origin in B, angular velocity in
  // P]; qacc is its time derivative: vdot, and d/dt(R^T omega) = R^T omegadot
  // (the R-dot term is -omega_P x omega_P = 0).
  const Vector3d omegadot_p = R.transpose() * Vector3d(ps.omegadot[0], ps.omegadot[1], ps.omegadot[2]);
  mjtNum* qpos = d->qpos + platform_qpos_;
  mjtNum* qvel = d->qvel + platform_dof_;
  mjtNum* qacc = d->qacc + platform_dof_;
  const double qv[4] = {quat.w(), quat.x(), quat.y(), quat.z()};
  for (int k = 0; k < 3; ++k) {
    qpos[k] = ps.p[k];
    qvel[k] = ps.v[k];
    qvel[3 + k] = omega_p[k];
    qacc[k] = ps.vdot[k];
    qacc[3 + k] = omegadot_p[k];
  }
  for (int k = 0; k < 4; ++k) qpos[3 + k] = qv[k];
  mj_kinematics(model_, d);
}

void mujoco_reference::set_state(const mechanism_state& s) {
  if (s.legs.size() != mech_.legs.size())
    throw std::invalid_argument("mujoco_reference: the state has " + std::to_string(s.legs.size()) +
                                " legs, the mechanism " + std::to_string(mech_.legs.size()));
  mjData* d = data_;
  for (std::size_t i = 0; i < s.legs.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      d->qpos[leg_qpos_[i][j]] = s.legs[i].q[j];
      d->qvel[leg_dof_[i][j]] = s.legs[i].qd[j];
      d->qacc[leg_dof_[i][j]] = s.legs[i].qdd[j];
    }
  }
  set_platform(s.platform);
  mj_fwdPosition(model_, d);
  mj_fwdVelocity(model_, d);
}

// d(tip site)/d(leg joints) in B, from mj_jacSite (needs mj_kinematics and mj_comPos).
Matrix3d mujoco_reference::tip_jacobian(std::size_t leg) {
  const int nv = model_->nv;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac(3, nv);
  mj_jacSite(model_, data_, jac.data(), nullptr, tip_site_[leg]);
  Matrix3d J;
  for (int j = 0; j < 3; ++j) J.col(j) = jac.col(leg_dof_[leg][static_cast<std::size_t>(j)]);
  return J;
}

// Newton's method on the tip site from q; true when it converged. Steps are
// capped so that a far start does not jump across the workspace.
bool mujoco_reference::newton_leg(std::size_t leg, const Vector3d& target, std::array<double, 3>& q) {
  mjData* d = data_;
  const double tol = 1e-13 * std::max(1.0, target.norm());
  int polish = 2;  // Newton steps past the tolerance, to reach rounding level
  for (int it = 0; it < 100; ++it) {
    for (std::size_t j = 0; j < 3; ++j) d->qpos[leg_qpos_[leg][j]] = q[j];
    mj_kinematics(model_, d);
    mj_comPos(model_, d);
    const Vector3d e = target - Eigen::Map<const Vector3d>(d->site_xpos + 3 * tip_site_[leg]);
    if (!e.allFinite()) return false;
    if (e.norm() < tol && polish-- == 0) return true;
    const Eigen::ColPivHouseholderQR<Matrix3d> qr(tip_jacobian(leg));
    if (qr.rank() < 3) return false;
    Vector3d dq = qr.solve(e);
    const double n = dq.norm();
    if (n > 0.5) dq *= 0.5 / n;
    for (int j = 0; j < 3; ++j) q[static_cast<std::size_t>(j)] += dq[j];
  }
  return false;
}

// Converged q within the joint ranges (angles wrapped to (-pi, pi]) and on the
// leg's branch; MuJoCo's data is left at q.
bool mujoco_reference::acceptable(std::size_t leg, const Vector3d& target, std::array<double, 3>& q) {
  if (!newton_leg(leg, target, q)) return false;
  const auto& ld = mech_.legs[leg];
  for (std::size_t j = 0; j < 3; ++j) {
    if (ld.joints[j].type == joint_type::revolute) q[j] = wrap_angle(q[j]);
    const auto& rg = ld.joints[j].range;
    if (rg && (q[j] < (*rg)[0] - 1e-12 || q[j] > (*rg)[1] + 1e-12)) return false;
  }
  return true;
}

std::optional<std::array<double, 3>> mujoco_reference::solve_leg(std::size_t leg, const Vector3d& target) {
  const auto& ld = mech_.legs[leg];
  mjData* d = data_;
  auto verdict = [&](const std::array<double, 3>& q) {
    for (std::size_t j = 0; j < 3; ++j) d->qpos[leg_qpos_[leg][j]] = q[j];
    mj_kinematics(model_, d);
    std::array<detail::joint_line, 3> axes;
    for (std::size_t j = 0; j < 3; ++j) {
      const int jnt = model_->dof_jntid[leg_dof_[leg][j]];
      axes[j].anchor = Eigen::Map<const Vector3d>(d->xanchor + 3 * jnt);
      axes[j].axis = Eigen::Map<const Vector3d>(d->xaxis + 3 * jnt);
    }
    return detail::check_branch(ld, q, axes, target);
  };
  // Seeds: the last solution, the assembled pose; then a grid over the
  // revolute angles and, for prismatic joints, the range or multiples of the reach.
  std::vector<std::array<double, 3>> seeds;
  if (last_[leg]) seeds.push_back(*last_[leg]);
  if (!seed_.empty()) seeds.push_back(seed_[leg]);
  for (auto q : seeds)
    if (acceptable(leg, target, q) && verdict(q).on_branch) return q;
  const double reach = (target - kk_fixed(ld.joints[0]).t).norm();
  std::array<std::vector<double>, 3> starts;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& jd = ld.joints[j];
    if (jd.type == joint_type::revolute)
      starts[j] = {0.3, -0.3, 1.5, -1.5, 2.7, -2.7};
    else if (jd.range)
      starts[j] = {0.5 * ((*jd.range)[0] + (*jd.range)[1]), (*jd.range)[0], (*jd.range)[1]};
    else
      starts[j] = {0.5 * reach, reach, 0.0, -0.5 * reach, -reach};
  }
  std::optional<std::array<double, 3>> fallback;
  for (double s0 : starts[0])
    for (double s1 : starts[1])
      for (double s2 : starts[2]) {
        std::array<double, 3> q{s0, s1, s2};
        if (!acceptable(leg, target, q)) continue;
        const detail::branch_verdict v = verdict(q);
        if (v.on_branch) return q;
        if (!v.typed && !fallback) fallback = q;
      }
  return fallback;
}

mechanism_state mujoco_reference::complete_state(const platform_state& ps, const std::array<double, 6>& wrench) {
  const mjModel* m = model_;
  mjData* d = data_;
  const std::size_t legs = mech_.legs.size();
  mechanism_state s;
  s.platform = ps;
  s.wrench = wrench;
  s.legs.resize(legs);
  set_platform(ps);
  std::vector<Vector3d> target(legs);
  for (std::size_t i = 0; i < legs; ++i) {
    target[i] = Eigen::Map<const Vector3d>(d->site_xpos + 3 * vertex_site_[i]);
    const auto q = solve_leg(i, target[i]);
    if (!q)
      throw kinematics_error(kinematic_failure::unreachable, static_cast<int>(i),
                             "MuJoCo reference: leg " + std::to_string(i + 1) +
                                 " cannot reach its vertex on its branch within its joint ranges");
    s.legs[i].q = *q;
    last_[i] = *q;
  }
  for (std::size_t i = 0; i < legs; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      d->qpos[leg_qpos_[i][j]] = s.legs[i].q[j];
      d->qvel[leg_dof_[i][j]] = 0.0;
      d->qacc[leg_dof_[i][j]] = 0.0;
    }
  mj_kinematics(m, d);
  mj_comPos(m, d);
  // Rates: J_tip qd = velocity of the vertex site (the platform's columns of its Jacobian).
  const int nv = m->nv;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jv(3, nv);
  const Eigen::Map<const Eigen::VectorXd> qvel(d->qvel, nv);
  std::vector<Eigen::PartialPivLU<Matrix3d>> lu(legs);
  for (std::size_t i = 0; i < legs; ++i) {
    const Matrix3d J = tip_jacobian(i);
    const Vector3d sv = Eigen::JacobiSVD<Matrix3d>(J).singularValues();
    if (!(sv[2] > 1e-10 * sv[0]))
      throw kinematics_error(kinematic_failure::leg_singular, static_cast<int>(i),
                             "MuJoCo reference: leg " + std::to_string(i + 1) + " is singular (tip Jacobian)");
    lu[i].compute(J);
    mj_jacSite(m, d, jv.data(), nullptr, vertex_site_[i]);
    const Vector3d qd = lu[i].solve(Vector3d(jv * qvel));
    for (std::size_t j = 0; j < 3; ++j) {
      s.legs[i].qd[j] = qd[static_cast<Eigen::Index>(j)];
      d->qvel[leg_dof_[i][j]] = s.legs[i].qd[j];
    }
  }
  // Accelerations: with the legs' qacc zero, MuJoCo's tip acceleration is the
  // velocity-product term, so J_tip qdd = a_vertex - a_tip. Both carry the same
  // -g of MuJoCo's world acceleration, which cancels.
  mj_comVel(m, d);
  mj_rnePostConstraint(m, d);
  for (std::size_t i = 0; i < legs; ++i) {
    mjtNum a_tip[6], a_vertex[6];
    mj_objectAcceleration(m, d, mjOBJ_SITE, tip_site_[i], a_tip, 0);
    mj_objectAcceleration(m, d, mjOBJ_SITE, vertex_site_[i], a_vertex, 0);
    const Vector3d qdd = lu[i].solve(Vector3d(a_vertex[3] - a_tip[3], a_vertex[4] - a_tip[4], a_vertex[5] - a_tip[5]));
    for (std::size_t j = 0; j < 3; ++j) s.legs[i].qdd[j] = qdd[static_cast<Eigen::Index>(j)];
  }
  return s;
}

Eigen::Matrix<double, 6, 1> mujoco_reference::inverse_dynamics(const platform_state& ps,
                                                               const std::array<double, 6>& wrench) {
  return inverse_dynamics(complete_state(ps, wrench));
}

Eigen::Matrix<double, 6, 1> mujoco_reference::inverse_dynamics(const mechanism_state& s) {
  set_state(s);
  const mjModel* m = model_;
  mjData* d = data_;
  const int nv = m->nv;
  const std::size_t legs = mech_.legs.size();

  // f = M qacc + c - qfrc_passive - Q_ext: what actuators and loops must supply.
  Eigen::VectorXd f(nv), q_ext = Eigen::VectorXd::Zero(nv);
  mj_rne(m, d, 1, f.data());
  for (int k = 0; k < nv; ++k) f[k] -= d->qfrc_passive[k];
  {
    const mjtNum force[3] = {s.wrench[0], s.wrench[1], s.wrench[2]};
    const mjtNum torque[3] = {s.wrench[3], s.wrench[4], s.wrench[5]};
    mjtNum point[3];
    mju_copy3(point, d->xpos + 3 * platform_body_);  // moment is about P's origin
    mj_applyFT(m, d, force, torque, point, platform_body_, q_ext.data());
  }
  f -= q_ext;

  // A = [S^T  J_c^T], J_c = d(leg tip)/dq - d(vertex)/dq, in B.
  const Eigen::Index n_unknown = 6 + 3 * static_cast<Eigen::Index>(legs);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nv, n_unknown);
  Eigen::Index col = 0;
  for (std::size_t i = 0; i < legs; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      if (mech_.legs[i].joints[j].active) A(leg_dof_[i][j], col++) = 1.0;
  using jac_t = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;  // MuJoCo: row-major 3 x nv
  jac_t jt(3, nv), jv(3, nv);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rp(d->xmat + 9 * platform_body_);
  const Eigen::Map<const Vector3d> pp(d->xpos + 3 * platform_body_);
  for (std::size_t i = 0; i < legs; ++i) {
    const int tip_body = leg_body_[i][2];
    mjtNum tip[3], vertex[3];
    mju_copy3(tip, d->site_xpos + 3 * tip_site_[i]);
    const Vector3d pv = pp + Rp * Vector3d(mech_.vertices[i][0], mech_.vertices[i][1], mech_.vertices[i][2]);
    for (int k = 0; k < 3; ++k) vertex[k] = pv[k];
    mj_jac(m, d, jt.data(), nullptr, tip, tip_body);
    mj_jac(m, d, jv.data(), nullptr, vertex, platform_body_);
    A.block(0, col, nv, 3) = (jt - jv).transpose();
    col += 3;
  }

  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < n_unknown) {
    throw kinematics_error(kinematic_failure::parallel_singular, -1,
                           "MuJoCo reference: [S^T J_c^T] has rank " + std::to_string(lu.rank()) + " < " +
                               std::to_string(n_unknown) + ": singular configuration");
  }
  const Eigen::VectorXd x = lu.solve(f);
  const double fn = f.norm();
  residual_ = (A * x - f).norm() / (fn > 0 ? fn : 1.0);
  mu_ = x.tail(3 * static_cast<Eigen::Index>(legs));
  return x.head<6>();
}

energy_parts mujoco_reference::energies(const mechanism_state& s) {
  set_state(s);
  mj_energyPos(model_, data_);
  mj_energyVel(model_, data_);
  return {data_->energy[0], data_->energy[1]};
}

double mujoco_reference::energy(const mechanism_state& s) {
  const energy_parts e = energies(s);
  return e.potential + e.kinetic;
}

}  // namespace pkmdyn::reference
