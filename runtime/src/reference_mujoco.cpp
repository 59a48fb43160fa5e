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

// Origin of a leg's last frame and its 3x3 position Jacobian.
Vector3d leg_tip(const leg_description& leg, const std::array<double, 3>& q, Matrix3d& jac) {
  frame T;
  std::array<Vector3d, 3> axis, origin;
  for (std::size_t j = 0; j < 3; ++j) {
    T = T * kk_fixed(leg.joints[j]);
    axis[j] = T.R.col(2);  // joint axis z (Rz, Tz follow)
    origin[j] = T.t;
    T = T * kk_joint(leg.joints[j], q[j]);
  }
  for (std::size_t j = 0; j < 3; ++j)
    jac.col(j) = leg.joints[j].type == joint_type::revolute ? Vector3d(axis[j].cross(T.t - origin[j])) : axis[j];
  return T.t;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * pi);
  return a <= -pi ? a + 2 * pi : a;
}

// Newton's method on the leg tip from one start; true when it converged.
bool solve_leg(const leg_description& leg, const Vector3d& target, std::array<double, 3>& q) {
  const double tol = 1e-13 * std::max(1.0, target.norm());
  int polish = 2;  // Newton steps past the tolerance, to reach rounding level
  for (int it = 0; it < 100; ++it) {
    Matrix3d J;
    const Vector3d e = target - leg_tip(leg, q, J);
    if (e.norm() < tol && polish-- == 0) return true;
    const Eigen::ColPivHouseholderQR<Matrix3d> qr(J);
    if (qr.rank() < 3) return false;
    Vector3d dq = qr.solve(e);
    const double n = dq.norm();
    if (n > 0.5) dq *= 0.5 / n;  // keep far starts from jumping across the workspace
    for (int j = 0; j < 3; ++j) q[j] += dq[j];
  }
  return false;
}

std::mutex& mujoco_load_mutex() {
  static std::mutex m;  // mj_loadXML keeps a global "last model"
  return m;
}

}  // namespace

std::optional<assembled_pose> assemble(const mechanism_description& mech, const std::array<double, 6>& pose) {
  check_supported(mech);
  pose_coordinates c;
  for (int k = 0; k < 6; ++k) c.x[k] = pose[k];
  const platform_state ps = platform_state_from_coordinates(c);
  assembled_pose out;
  out.R = ps.R;
  out.p = ps.p;
  const Matrix3d R = row_major(ps.R);
  const Vector3d p(ps.p[0], ps.p[1], ps.p[2]);
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const auto& leg = mech.legs[i];
    const Vector3d target = p + R * Vector3d(mech.vertices[i][0], mech.vertices[i][1], mech.vertices[i][2]);
    const double reach = (target - kk_fixed(leg.joints[0]).t).norm();
    // Starts: a grid over the revolute angles, and for prismatic joints the
    // range middle or a few multiples of the distance to the target.
    std::array<std::vector<double>, 3> starts;
    for (std::size_t j = 0; j < 3; ++j) {
      const auto& jd = leg.joints[j];
      if (jd.type == joint_type::revolute)
        starts[j] = {0.3, -0.3, 1.5, -1.5, 2.7, -2.7};
      else if (jd.range)
        starts[j] = {0.5 * ((*jd.range)[0] + (*jd.range)[1]), (*jd.range)[0], (*jd.range)[1]};
      else
        starts[j] = {0.5 * reach, reach, 0.0, -0.5 * reach, -reach};
    }
    int second_revolute = -1;
    for (int j = 0, nr = 0; j < 3; ++j)
      if (leg.joints[j].type == joint_type::revolute && ++nr == 2) second_revolute = j;
    std::optional<std::array<double, 3>> best, fallback;
    for (double s0 : starts[0]) {
      for (double s1 : starts[1]) {
        for (double s2 : starts[2]) {
          std::array<double, 3> q{s0, s1, s2};
          if (!solve_leg(leg, target, q)) continue;
          bool in_range = true;
          for (std::size_t j = 0; j < 3; ++j) {
            if (leg.joints[j].type == joint_type::revolute) q[j] = wrap_angle(q[j]);
            const auto& rg = leg.joints[j].range;
            if (rg && (q[j] < (*rg)[0] - 1e-12 || q[j] > (*rg)[1] + 1e-12)) in_range = false;
          }
          if (!in_range) continue;
          if (!fallback) fallback = q;
          if (second_revolute < 0 || std::sin(q[second_revolute]) * leg.elbow > 0) {
            best = q;
            break;
          }
        }
        if (best) break;
      }
      if (best) break;
    }
    if (!best) best = fallback;
    if (!best) return std::nullopt;
    out.q.push_back(*best);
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
    for (std::size_t j = 0; j < 3; ++j) {
      const auto& jd = leg.joints[j];
      const double q_ref = pose ? pose->q[i][j] : 0.0;
      const frame f = body_frame(jd, q_ref);
      os << indent << "<body name=\"" << li << "_link" << j + 1 << "\" pos=\"";
      w.vec(f.t);
      os << "\" quat=\"";
      w.quat(f.R);
      os << "\">\n";
      const std::string inner = indent + "  ";
      os << inner << "<joint name=\"" << li << "_joint" << j + 1 << "\" type=\""
         << (jd.type == joint_type::revolute ? "hinge" : "slide")
         << "\" pos=\"0 0 0\" axis=\"0 0 1\" ref=\"" << q_ref
         << "\" damping=\"0\" armature=\"0\" frictionloss=\"0\" stiffness=\"0\"";
      if (jd.range) os << " limited=\"true\" range=\"" << (*jd.range)[0] << ' ' << (*jd.range)[1] << "\"";
      os << "/>\n";
      write_inertial(w, leg.bodies[j], inner);
      if (j == 2) os << inner << "<site name=\"" << li << "_tip\" pos=\"0 0 0\"/>\n";
      indent = inner;
    }
    for (std::size_t j = 3; j-- > 0;) {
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
      leg_body_[i][j] = find(mjOBJ_BODY, suffix + "link" + std::to_string(j + 1));
      const int jnt = find(mjOBJ_JOINT, suffix + "joint" + std::to_string(j + 1));
      leg_qpos_[i][j] = model_->jnt_qposadr[jnt];
      leg_dof_[i][j] = model_->jnt_dofadr[jnt];
    }
  }
  platform_body_ = find(mjOBJ_BODY, "platform");
  const int free = find(mjOBJ_JOINT, "platform_free");
  platform_qpos_ = model_->jnt_qposadr[free];
  platform_dof_ = model_->jnt_dofadr[free];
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
  const auto& ps = s.platform;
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
  mj_fwdPosition(model_, d);
  mj_fwdVelocity(model_, d);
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
    mju_copy3(tip, d->xpos + 3 * tip_body);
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
