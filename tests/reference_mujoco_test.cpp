// The MuJoCo reference: model construction checks, MuJoCo conventions, its own
// completion of the leg state from the platform state, the paper's trajectories
// against tests/data/paper{A,B}.csv, the Gough-Stewart platform against
// tests/data/gough-stewart.csv, and the power balance.
// What it shares with the library: the numeric description and the trajectory
// evaluation of common/ (pkmdyn/description.hpp, state.hpp, trajectory.hpp), and
// where PKMDYN_TEST_HAVE_LOADER is set the YAML loader, to read the shipped
// configs and the Gough-Stewart trajectory. Everything else it needs (MEPaM's
// description, KK forward kinematics, the closed-form and Newton IGM, finite
// differences) is written here, straight from mepam-model.md and general-legs.md.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"
#if __has_include("pkmdyn/generator/mechanism.hpp")
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#define PKMDYN_TEST_HAVE_LOADER 1
#endif

using pkmdyn::reference::mujoco_reference;

namespace {

constexpr double pi = 3.14159265358979323846;

pkmdyn::angle pi_angle(long num, long den) {
  pkmdyn::angle a;
  a.value = pi * static_cast<double>(num) / static_cast<double>(den);
  a.exact = true;
  a.pi_num = num;
  a.pi_den = den;
  return a;
}

pkmdyn::body_description body(std::array<double, 9> J_micro, std::array<double, 3> ms, double m) {
  pkmdyn::body_description b;
  for (int k = 0; k < 9; ++k) b.J[k] = J_micro[k] * 1e-6;
  b.ms = ms;
  b.m = m;
  return b;
}

// MEPaM, mepam-model.md sections 2 and 7.
pkmdyn::mechanism_description mepam() {
  using pkmdyn::joint_type;
  pkmdyn::mechanism_description mech;
  mech.name = "mepam";
  mech.source = "reference_mujoco_test";
  mech.gravity = {0, 0, -9.81};
  const std::array<pkmdyn::angle, 3> gammas{pi_angle(1, 2), pi_angle(7, 6), pi_angle(11, 6)};
  for (int i = 0; i < 3; ++i) {
    pkmdyn::leg_description leg;
    leg.name = std::to_string(i + 1);
    leg.elbow = 1;
    leg.motors = {1, 0, 1, 1};
    pkmdyn::joint_description j1, j2, j3;
    j1.type = joint_type::revolute;
    j1.active = true;
    j1.gamma = gammas[i];
    j1.b = 0.11;
    j1.alpha = pi_angle(1, 2);
    j1.d = 0.0;
    j1.r = 0.167;
    j2.type = joint_type::revolute;
    j2.active = true;
    j2.d = 0.137;
    j3.type = joint_type::prismatic;
    j3.active = false;
    j3.alpha = pi_angle(1, 1);
    j3.d = 0.1375;
    leg.joints = {j1, j2, j3};
    leg.bodies = {
        body({2.851, 0, -0.7160, 0, 196.5, 0, -0.7160, 0, 199.0}, {0.0021, 0, -5.913e-6}, 0.0415),
        body({25.28, 2.961, 15.32, 2.961, 266.6, -0.0150, 15.32, -0.0150, 243.6}, {0.0023, 3.906e-5, -4.576e-4},
             0.0544),
        body({524.9, 0, 0, 0, 524.9, 0, 0, 0, 0.1970}, {0, 0, -3.94e-3}, 0.0394)};
    mech.legs.push_back(leg);
  }
  const double d3 = 0.052, psi = pi / 6;
  mech.vertices = {{d3, 0, 0}, {-d3 * std::sin(psi), d3 * std::cos(psi), 0}, {-d3 * std::sin(psi), -d3 * std::cos(psi), 0}};
  mech.platform = body({34.16, -0.0500, -0.0070, -0.0500, 34.10, 0.0160, -0.0070, 0.0160, 63.13},
                       {3.723e-6, -6.101e-6, 33.97e-6}, 0.0809);
  mech.home = std::array<double, 6>{0, 0, 0.26, 0, 0, 0};
  return mech;
}

// ---- KK forward kinematics, straight from the spec's formula -------------------------

Eigen::Matrix4d rz(double a) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(0, 0) = std::cos(a);
  T(0, 1) = -std::sin(a);
  T(1, 0) = std::sin(a);
  T(1, 1) = std::cos(a);
  return T;
}
Eigen::Matrix4d rx(double a) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(1, 1) = std::cos(a);
  T(1, 2) = -std::sin(a);
  T(2, 1) = std::sin(a);
  T(2, 2) = std::cos(a);
  return T;
}
Eigen::Matrix4d tz(double z) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(2, 3) = z;
  return T;
}
Eigen::Matrix4d tx(double x) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(0, 3) = x;
  return T;
}

// T(j-1, j) = Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r).
Eigen::Matrix4d kk(const pkmdyn::joint_description& j, double q) {
  const bool rev = j.type == pkmdyn::joint_type::revolute;
  const double theta = rev ? q : j.theta.value;
  const double r = rev ? j.r : q;
  return rz(j.gamma.value) * tz(j.b) * rx(j.alpha.value) * tx(j.d) * rz(theta) * tz(r);
}

// Base-frame poses of a leg's three frames.
std::array<Eigen::Matrix4d, 3> leg_frames(const pkmdyn::leg_description& leg, const std::array<double, 3>& q) {
  std::array<Eigen::Matrix4d, 3> out;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int j = 0; j < 3; ++j) out[j] = T = T * kk(leg.joints[j], q[j]);
  return out;
}

// The spherical joint's centre: B_T_3 tip.
Eigen::Vector3d tip_point(const pkmdyn::leg_description& leg, const std::array<Eigen::Matrix4d, 3>& T) {
  return (T[2] * Eigen::Vector4d(leg.tip[0], leg.tip[1], leg.tip[2], 1.0)).head<3>();
}

Eigen::Matrix3d rot(const std::array<double, 9>& R) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
}
Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

// ---- closed-form IGM (mepam-model.md section 2) and finite differences -------------

std::array<double, 3> igm_leg(const pkmdyn::mechanism_description& mech, std::size_t i,
                              const pkmdyn::platform_state& ps) {
  const auto& leg = mech.legs[i];
  const Eigen::Vector3d target = vec(ps.p) + rot(ps.R) * vec(mech.vertices[i]);
  const auto& j1 = leg.joints[0];
  const Eigen::Matrix4d F = rz(j1.gamma.value) * tz(j1.b) * rx(j1.alpha.value) * tx(j1.d) * tz(j1.r);
  const Eigen::Vector4d local = F.inverse() * Eigen::Vector4d(target[0], target[1], target[2], 1.0);
  const double x = local[0], y = local[1], z = local[2];
  const double d1 = leg.joints[1].d, d2 = leg.joints[2].d;
  const double c = (x * x + y * y - d1 * d1 - d2 * d2) / (2 * d1 * d2);
  REQUIRE(std::abs(c) <= 1.0);
  const double bb = leg.elbow * std::acos(c);
  const double ba = std::atan2(y, x) - std::atan2(d2 * std::sin(bb), d1 + d2 * std::cos(bb));
  return {ba, bb, -z};
}

// Joint values along the trajectory, angles unwrapped toward `near`.
std::vector<std::array<double, 3>> igm(const pkmdyn::mechanism_description& mech, const pkmdyn::platform_state& ps,
                                       const std::vector<std::array<double, 3>>* near = nullptr) {
  std::vector<std::array<double, 3>> q;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    auto qi = igm_leg(mech, i, ps);
    if (near) {
      for (int j = 0; j < 2; ++j) qi[j] += 2 * pi * std::round(((*near)[i][j] - qi[j]) / (2 * pi));
    }
    q.push_back(qi);
  }
  return q;
}

// Full state at t: the platform analytically, the legs by 8th-order central
// differences of the IGM with step h.
pkmdyn::mechanism_state state_at(const pkmdyn::mechanism_description& mech, const pkmdyn::trajectory_description& tr,
                                 double t, double h = 0.01) {
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  static const double d2[4] = {8.0 / 5, -1.0 / 5, 8.0 / 315, -1.0 / 560};
  static const double d2_0 = -205.0 / 72;
  pkmdyn::mechanism_state s;
  s.platform = pkmdyn::evaluate(tr, t);
  const auto q0 = igm(mech, s.platform);
  s.legs.resize(mech.legs.size());
  for (std::size_t i = 0; i < q0.size(); ++i) {
    s.legs[i].q = q0[i];
    for (int j = 0; j < 3; ++j) s.legs[i].qdd[j] = d2_0 * q0[i][j];
  }
  for (int k = 1; k <= 4; ++k) {
    const auto qp = igm(mech, pkmdyn::evaluate(tr, t + k * h), &q0);
    const auto qm = igm(mech, pkmdyn::evaluate(tr, t - k * h), &q0);
    for (std::size_t i = 0; i < q0.size(); ++i) {
      for (int j = 0; j < 3; ++j) {
        s.legs[i].qd[j] += d1[k - 1] * (qp[i][j] - qm[i][j]) / h;
        s.legs[i].qdd[j] += d2[k - 1] * (qp[i][j] + qm[i][j]);
      }
    }
  }
  for (auto& l : s.legs)
    for (int j = 0; j < 3; ++j) l.qdd[j] /= h * h;
  return s;
}

// The active joint rates, legs in order.
Eigen::Matrix<double, 6, 1> active_rates(const pkmdyn::mechanism_description& mech, const pkmdyn::mechanism_state& s) {
  Eigen::Matrix<double, 6, 1> r;
  int k = 0;
  for (std::size_t i = 0; i < mech.legs.size(); ++i)
    for (int j = 0; j < 3; ++j)
      if (mech.legs[i].joints[j].active) r[k++] = s.legs[i].qd[j];
  return r;
}

struct csv_table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int column(const std::string& n) const {
    const auto it = std::find(names.begin(), names.end(), n);
    REQUIRE(it != names.end());
    return static_cast<int>(it - names.begin());
  }
};

csv_table read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  csv_table t;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream hs(line);
  while (std::getline(hs, cell, ',')) t.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    REQUIRE(row.size() == t.names.size());
    t.rows.push_back(row);
  }
  return t;
}

std::string data_path(const std::string& name) { return std::string(PKMDYN_SOURCE_DIR) + "/tests/data/" + name; }

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("reference: the compiled model carries the description's inertia", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  const mjModel* m = ref.model();
  REQUIRE(m->nv == 15);
  REQUIRE(m->nq == 16);
  double total = 0.0;
  auto check_body = [&](int id, const pkmdyn::body_description& b) {
    CHECK(m->body_mass[id] == Approx(b.m).epsilon(1e-15));
    total += m->body_mass[id];
    const Eigen::Vector3d s(m->body_ipos[3 * id], m->body_ipos[3 * id + 1], m->body_ipos[3 * id + 2]);
    mjtNum Ri[9];
    mju_quat2Mat(Ri, m->body_iquat + 4 * id);
    const Eigen::Matrix3d R = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Ri);
    const Eigen::Vector3d I(m->body_inertia[3 * id], m->body_inertia[3 * id + 1], m->body_inertia[3 * id + 2]);
    // Back to the origin (parallel-axis theorem): J = R I R^T + m (|s|^2 1 - s s^T).
    const Eigen::Matrix3d J = R * I.asDiagonal() * R.transpose() +
                              b.m * (s.squaredNorm() * Eigen::Matrix3d::Identity() - s * s.transpose());
    const Eigen::Matrix3d J_ref = rot(b.J);
    CHECK((J - J_ref).cwiseAbs().maxCoeff() < 1e-12 * J_ref.cwiseAbs().maxCoeff());
    CHECK((b.m * s - vec(b.ms)).norm() < 1e-14 * std::max(vec(b.ms).norm(), 1e-3));
  };
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) check_body(ref.body_id(i, j), mech.legs[i].bodies[j]);
  check_body(ref.platform_body_id(), mech.platform);
  CHECK(total == Approx(3 * (0.0415 + 0.0544 + 0.0394) + 0.0809).epsilon(1e-14));
  CHECK(m->opt.gravity[2] == -9.81);
  CHECK((m->opt.disableflags & mjDSBL_CONTACT) != 0);
  CHECK((m->opt.enableflags & mjENBL_ENERGY) != 0);
  for (int k = 0; k < m->nv; ++k) {
    CHECK(m->dof_damping[k] == 0.0);
    CHECK(m->dof_armature[k] == 0.0);
    CHECK(m->dof_frictionloss[k] == 0.0);
  }
}

TEST_CASE("reference: MuJoCo body frames are the KK frames", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    pkmdyn::mechanism_state s;
    s.legs.resize(3);
    for (auto& l : s.legs) l.q = {u(rng), u(rng), 0.05 * u(rng)};
    pkmdyn::pose_coordinates c;
    for (int k = 0; k < 6; ++k) c.x[k] = 0.3 * u(rng);
    s.platform = pkmdyn::platform_state_from_coordinates(c);
    ref.set_state(s);
    const mjData* d = ref.data();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto T = leg_frames(mech.legs[i], s.legs[i].q);
      for (std::size_t j = 0; j < 3; ++j) {
        const int b = ref.body_id(i, j);
        const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
        const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
        worst = std::max(worst, (x - T[j].block<3, 1>(0, 3)).cwiseAbs().maxCoeff());
        worst = std::max(worst, (R - T[j].block<3, 3>(0, 0)).cwiseAbs().maxCoeff());
      }
    }
    const int b = ref.platform_body_id();
    const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
    worst = std::max(worst, (x - vec(s.platform.p)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (R - rot(s.platform.R)).cwiseAbs().maxCoeff());
  }
  std::printf("body frames vs KK forward kinematics: max deviation %.2e\n", worst);
  CHECK(worst < 1e-14);
}

TEST_CASE("reference: the model is assembled at home and closed by connect constraints", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  REQUIRE(ref.has_loop_constraints());
  const mjModel* m = ref.model();
  REQUIRE(m->neq == 3);
  CHECK(ref.mjcf().find("<connect") != std::string::npos);
  // The leg-side anchor MuJoCo derived from qpos0 is the origin of frame 3i.
  for (int e = 0; e < 3; ++e) {
    CHECK(m->eq_type[e] == mjEQ_CONNECT);
    for (int k = 0; k < 3; ++k) CHECK(std::abs(m->eq_data[e * mjNEQDATA + 3 + k]) < 1e-14);
  }
  // qpos0 holds the closed-form IGM at home (l = 0.115).
  pkmdyn::pose_coordinates c;
  c.x = *mech.home;
  const auto q_home = igm(mech, pkmdyn::platform_state_from_coordinates(c));
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      const int jnt = m->dof_jntid[ref.dof(i, j)];
      CHECK(m->qpos0[m->jnt_qposadr[jnt]] == Approx(q_home[i][j]).margin(1e-13));
    }
    CHECK(q_home[i][2] == Approx(0.115).epsilon(1e-12));
  }
  // Without a home pose the model has no loops but the same dynamics.
  auto open = mech;
  open.home.reset();
  mujoco_reference ref_open(open);
  CHECK_FALSE(ref_open.has_loop_constraints());
  CHECK(ref_open.model()->neq == 0);
  const auto tr = pkmdyn::paper_trajectory('A');
  const auto s = state_at(mech, tr, 1.3);
  CHECK((ref.inverse_dynamics(s) - ref_open.inverse_dynamics(s)).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("reference: free-joint velocity and acceleration conventions", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  const auto tr = pkmdyn::paper_trajectory('A');
  const auto s = state_at(mech, tr, 2.7);
  ref.set_state(s);
  const mjModel* m = ref.model();
  mjData* d = ref.data();
  const auto& ps = s.platform;
  const Eigen::Matrix3d R = rot(ps.R);

  // mj_objectVelocity: [omega; v] at the body origin.
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_XBODY, ref.platform_body_id(), vel, 0);
  CHECK((Eigen::Vector3d(vel[0], vel[1], vel[2]) - vec(ps.omega)).norm() < 1e-14);
  CHECK((Eigen::Vector3d(vel[3], vel[4], vel[5]) - vec(ps.v)).norm() < 1e-14);
  mj_objectVelocity(m, d, mjOBJ_XBODY, ref.platform_body_id(), vel, 1);
  CHECK((Eigen::Vector3d(vel[0], vel[1], vel[2]) - R.transpose() * vec(ps.omega)).norm() < 1e-14);
  CHECK((Eigen::Vector3d(vel[3], vel[4], vel[5]) - R.transpose() * vec(ps.v)).norm() < 1e-14);

  // mj_objectAcceleration (after mj_rnePostConstraint, world acceleration -g):
  // classical acceleration of the origin, here vdot - g, and omegadot.
  mj_rnePostConstraint(m, d);
  mjtNum acc[6];
  const Eigen::Vector3d g = vec(mech.gravity);
  mj_objectAcceleration(m, d, mjOBJ_XBODY, ref.platform_body_id(), acc, 0);
  CHECK((Eigen::Vector3d(acc[0], acc[1], acc[2]) - vec(ps.omegadot)).norm() < 1e-13);
  CHECK((Eigen::Vector3d(acc[3], acc[4], acc[5]) - (vec(ps.vdot) - g)).norm() < 1e-13);

  // The leg tips move with the vertices (consistency of the FD leg state).
  double worst_v = 0.0, worst_a = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d rho = R * vec(mech.vertices[i]);
    const Eigen::Vector3d w = vec(ps.omega);
    const Eigen::Vector3d v_vertex = vec(ps.v) + w.cross(rho);
    const Eigen::Vector3d a_vertex = vec(ps.vdot) + vec(ps.omegadot).cross(rho) + w.cross(w.cross(rho));
    mj_objectVelocity(m, d, mjOBJ_XBODY, ref.body_id(i, 2), vel, 0);
    mj_objectAcceleration(m, d, mjOBJ_XBODY, ref.body_id(i, 2), acc, 0);
    worst_v = std::max(worst_v, (Eigen::Vector3d(vel[3], vel[4], vel[5]) - v_vertex).norm() / v_vertex.norm());
    worst_a = std::max(worst_a, (Eigen::Vector3d(acc[3], acc[4], acc[5]) - (a_vertex - g)).norm() / a_vertex.norm());
  }
  std::printf("leg tip vs vertex at t = 2.7 (FD leg rates): velocity %.2e, acceleration %.2e relative\n", worst_v,
              worst_a);
  CHECK(worst_v < 1e-10);
  CHECK(worst_a < 1e-8);

  // mj_rne with qacc is M qacc + c.
  Eigen::VectorXd rne(m->nv), qacc(m->nv), bias(m->nv);
  mj_rne(m, d, 1, rne.data());
  for (int k = 0; k < m->nv; ++k) {
    qacc[k] = d->qacc[k];
    bias[k] = d->qfrc_bias[k];
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m->nv, m->nv);
  mj_fullM(m, M.data(), d->qM);
  CHECK((M * qacc + bias - rne).norm() < 1e-14 * rne.norm());
}

namespace {

void compare_with_paper(char which) {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  const auto tr = pkmdyn::paper_trajectory(which);
  const auto table = read_csv(data_path(std::string("paper") + which + ".csv"));
  REQUIRE(table.rows.size() == 201);
  const char* lambda_names[6] = {"lambda_1a", "lambda_1b", "lambda_2a", "lambda_2b", "lambda_3a", "lambda_3b"};
  const char* tau_names[6] = {"tau_1a", "tau_1b", "tau_2a", "tau_2b", "tau_3a", "tau_3b"};
  const char* q_names[9] = {"beta_1a", "beta_1b", "l_1", "beta_2a", "beta_2b", "l_2", "beta_3a", "beta_3b", "l_3"};
  const std::size_t n = table.rows.size();
  Eigen::MatrixXd got(n, 12), want(n, 12), q_got(n, 9), q_want(n, 9);
  double worst_residual = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    const double t = table.rows[r][table.column("t")];
    CHECK(t == Approx(tr.time(static_cast<int>(r))).margin(1e-12));
    const auto s = state_at(mech, tr, t);
    const auto lambda = ref.inverse_dynamics(s);
    worst_residual = std::max(worst_residual, ref.residual());
    for (int k = 0; k < 6; ++k) {
      got(r, k) = lambda[k];
      want(r, k) = table.rows[r][table.column(lambda_names[k])];
      want(r, 6 + k) = table.rows[r][table.column(tau_names[k])];
    }
    for (int i = 0; i < 3; ++i) {
      got(r, 6 + 2 * i) = lambda[2 * i] - lambda[2 * i + 1];  // tau = A^-T lambda
      got(r, 6 + 2 * i + 1) = lambda[2 * i + 1];
      for (int j = 0; j < 3; ++j) {
        q_got(r, 3 * i + j) = s.legs[i].q[j];
        q_want(r, 3 * i + j) = table.rows[r][table.column(q_names[3 * i + j])];
      }
    }
  }
  double worst = 0.0, worst_q = 0.0;
  std::printf("trajectory %c vs paper%c.csv, max_t|got-ref| / max_t|ref|:\n", which, which);
  for (int k = 0; k < 12; ++k) {
    const double rel = max_abs(got.col(k) - want.col(k)) / max_abs(want.col(k));
    std::printf("  %-9s %.2e\n", k < 6 ? lambda_names[k] : tau_names[k - 6], rel);
    worst = std::max(worst, rel);
  }
  for (int k = 0; k < 9; ++k)
    worst_q = std::max(worst_q, max_abs(q_got.col(k) - q_want.col(k)) / max_abs(q_want.col(k)));
  std::printf("  worst torque column %.2e, joint values %.2e, solve residual %.2e\n", worst, worst_q,
              worst_residual);
  // Measured: 2.3e-12 (A), 2.6e-12 (B), the limit of the two programs' finite
  // differences (h = 0.01 s here; 0.005 s gives 3e-12 / 5e-12, 0.02 s 6e-11 / 7e-10).
  CHECK(worst_q < 1e-13);
  CHECK(worst < 1e-10);
  CHECK(worst_residual < 1e-12);
}

}  // namespace

TEST_CASE("reference: torques along trajectory A match paperA.csv", "[reference][paper]") { compare_with_paper('A'); }

TEST_CASE("reference: torques along trajectory B match paperB.csv", "[reference][paper]") { compare_with_paper('B'); }

TEST_CASE("reference: power balance sum lambda betadot = dE/dt along trajectory A", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  const auto tr = pkmdyn::paper_trajectory('A');
  const double h = 0.01;
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  const int n = 101;
  Eigen::VectorXd power(n), dE(n);
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    const auto s = state_at(mech, tr, t);
    power[k] = ref.inverse_dynamics(s).dot(active_rates(mech, s));
    double e = 0.0;
    for (int j = 1; j <= 4; ++j) e += d1[j - 1] * (ref.energy(state_at(mech, tr, t + j * h)) -
                                                  ref.energy(state_at(mech, tr, t - j * h)));
    dE[k] = e / h;
  }
  const double rel = max_abs(power - dE) / max_abs(power);
  std::printf("power balance along A (101 samples): max|P - dE/dt| / max|P| = %.2e (max|P| = %.3e W)\n", rel,
              max_abs(power));
  CHECK(rel < 1e-10);  // measured 2.2e-12
  // The energy has both parts, and the potential one is -m g . com summed.
  const auto s = state_at(mech, tr, 0.0);
  const auto parts = ref.energies(s);
  CHECK(parts.kinetic >= 0.0);
  double pot = 0.0;
  const mjModel* m = ref.model();
  const mjData* d = ref.data();
  for (int b = 1; b < m->nbody; ++b)
    pot -= m->body_mass[b] * (mech.gravity[0] * d->xipos[3 * b] + mech.gravity[1] * d->xipos[3 * b + 1] +
                              mech.gravity[2] * d->xipos[3 * b + 2]);
  CHECK(parts.potential == Approx(pot).epsilon(1e-14));
}

TEST_CASE("reference: an external wrench costs exactly its power", "[reference]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  const auto tr = pkmdyn::paper_trajectory('B');
  auto s = state_at(mech, tr, 4.2);
  const auto lambda0 = ref.inverse_dynamics(s);
  s.wrench = {0.3, -0.2, 0.5, 0.01, 0.02, -0.015};
  const auto lambda1 = ref.inverse_dynamics(s);
  // Actuators balance the wrench: lambda_w . betadot + f . v + n . omega = 0.
  const double p_act = (lambda1 - lambda0).dot(active_rates(mech, s));
  const double p_ext = s.wrench[0] * s.platform.v[0] + s.wrench[1] * s.platform.v[1] +
                       s.wrench[2] * s.platform.v[2] + s.wrench[3] * s.platform.omega[0] +
                       s.wrench[4] * s.platform.omega[1] + s.wrench[5] * s.platform.omega[2];
  std::printf("external wrench power: actuators %.6e W, wrench %.6e W\n", p_act, p_ext);
  CHECK(std::abs(p_act + p_ext) < 1e-9 * std::abs(p_ext));
  // A pure force along the vertical at rest: the actuators carry it like weight.
  auto still = s;
  for (auto& l : still.legs) l.qd = l.qdd = {0, 0, 0};
  still.platform.v = still.platform.omega = still.platform.vdot = still.platform.omegadot = {0, 0, 0};
  still.wrench = {0, 0, 0, 0, 0, 0};
  const auto lambda_rest = ref.inverse_dynamics(still);
  still.wrench = {0, 0, -0.0809 * 9.81, 0, 0, 0};
  const auto lambda_heavy = ref.inverse_dynamics(still);
  // Doubling the platform's weight (its com is near P's origin) changes torques;
  // the difference must be linear in the wrench.
  still.wrench = {0, 0, -2 * 0.0809 * 9.81, 0, 0, 0};
  const auto lambda_heavier = ref.inverse_dynamics(still);
  CHECK(((lambda_heavier - lambda_heavy) - (lambda_heavy - lambda_rest)).norm() <
        1e-12 * (lambda_heavy - lambda_rest).norm());
}

TEST_CASE("reference: unsupported mechanisms and bad inertia are refused", "[reference]") {
  auto two_joints = mepam();
  two_joints.legs[1].joints.pop_back();
  two_joints.legs[1].bodies.pop_back();
  CHECK_THROWS_AS(mujoco_reference(two_joints), pkmdyn::input_error);

  auto five_active = mepam();
  five_active.legs[2].joints[1].active = false;
  CHECK_THROWS_AS(mujoco_reference(five_active), pkmdyn::input_error);

  auto bad_mass = mepam();
  bad_mass.legs[0].bodies[1].m = -1.0;
  try {
    mujoco_reference r(bad_mass);
    FAIL("a negative mass compiled");
  } catch (const std::runtime_error& e) {
    std::printf("negative mass refused: %s\n", e.what());
    CHECK(std::string(e.what()).find("MuJoCo") != std::string::npos);
  }

  auto wrong_state = mepam();
  mujoco_reference ref(wrong_state);
  pkmdyn::mechanism_state s;
  s.legs.resize(2);
  CHECK_THROWS_AS(ref.inverse_dynamics(s), std::invalid_argument);
}

namespace {

pkmdyn::angle plain_angle(double v) {
  pkmdyn::angle a;
  a.value = v;
  a.exact = false;
  return a;
}

// A mechanism of the supported class that is not MEPaM: skewed revolute axes,
// a constant theta on a prismatic joint, an active prismatic joint, nonzero
// gamma and b past the first joint. Its vertices are placed where the legs
// reach at the chosen home joint values, so it is assembled by construction.
pkmdyn::mechanism_description odd_mechanism(std::vector<std::array<double, 3>>& q_home) {
  using pkmdyn::joint_type;
  auto mech = mepam();
  mech.name = "odd <test> & co";
  mech.gravity = {0.5, -0.3, -9.7};
  auto& a = mech.legs[0].joints;
  a[0].d = 0.01;
  a[1].gamma = plain_angle(0.1);
  a[1].b = 0.02;
  a[1].alpha = plain_angle(0.3);
  a[2].theta = plain_angle(0.2);
  // Leg 2: R (vertical axis) - P (active, horizontal) - P (tilted): a
  // cylindrical arm whose last slide is neither vertical nor horizontal.
  auto& b = mech.legs[1].joints;
  b[0] = {};
  b[0].type = joint_type::revolute;
  b[0].active = true;
  b[0].gamma = pi_angle(7, 6);
  b[0].b = 0.05;
  b[0].d = 0.167;
  b[0].r = 0.02;
  b[1] = {};
  b[1].type = joint_type::prismatic;
  b[1].active = true;
  b[1].alpha = pi_angle(1, 2);
  b[1].d = 0.01;
  b[1].theta = plain_angle(0.4);
  b[2] = {};
  b[2].type = joint_type::prismatic;
  b[2].active = false;
  b[2].alpha = plain_angle(pi / 2 + 0.3);
  b[2].d = 0.05;
  mech.legs[2].joints[0].alpha = plain_angle(1.2);
  mech.legs[2].elbow = -1;
  q_home = {{0.3, 2.5, 0.115}, {0.3, 0.12, 0.1}, {-0.2, -2.2, 0.1}};
  const std::array<double, 6> home{0.01, -0.02, 0.25, 0.1, -0.05, 0.2};
  mech.home = home;
  pkmdyn::pose_coordinates c;
  c.x = home;
  const auto ps = pkmdyn::platform_state_from_coordinates(c);
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d tip = leg_frames(mech.legs[i], q_home[i])[2].block<3, 1>(0, 3);
    const Eigen::Vector3d v = rot(ps.R).transpose() * (tip - vec(ps.p));
    mech.vertices[i] = {v[0], v[1], v[2]};
  }
  return mech;
}

// Newton's method on each leg tip, seeded (test-side IGM for any leg).
std::vector<std::array<double, 3>> igm_newton(const pkmdyn::mechanism_description& mech,
                                              const pkmdyn::platform_state& ps,
                                              const std::vector<std::array<double, 3>>& seed) {
  auto q = seed;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const Eigen::Vector3d target = vec(ps.p) + rot(ps.R) * vec(mech.vertices[i]);
    for (int it = 0; it < 30; ++it) {
      const auto T = leg_frames(mech.legs[i], q[i]);
      const Eigen::Vector3d tip = tip_point(mech.legs[i], T);
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d z = T[j].block<3, 1>(0, 2), o = T[j].block<3, 1>(0, 3);
        J.col(j) = mech.legs[i].joints[j].type == pkmdyn::joint_type::revolute ? Eigen::Vector3d(z.cross(tip - o)) : z;
      }
      const Eigen::Vector3d dq = J.partialPivLu().solve(target - tip);
      for (int j = 0; j < 3; ++j) q[i][j] += dq[j];
      if (dq.norm() < 1e-15 && it > 2) break;
    }
    const Eigen::Vector3d tip = tip_point(mech.legs[i], leg_frames(mech.legs[i], q[i]));
    INFO("leg " << i + 1 << ": seed " << seed[i][0] << ' ' << seed[i][1] << ' ' << seed[i][2] << ", q " << q[i][0]
                << ' ' << q[i][1] << ' ' << q[i][2]);
    REQUIRE((tip - target).norm() < 1e-14);
  }
  return q;
}

pkmdyn::mechanism_state state_newton(const pkmdyn::mechanism_description& mech,
                                     const pkmdyn::trajectory_description& tr, double t,
                                     const std::vector<std::array<double, 3>>& seed, double h = 0.01) {
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  static const double d2[4] = {8.0 / 5, -1.0 / 5, 8.0 / 315, -1.0 / 560};
  pkmdyn::mechanism_state s;
  s.platform = pkmdyn::evaluate(tr, t);
  const auto q0 = igm_newton(mech, s.platform, seed);
  s.legs.resize(mech.legs.size());
  for (std::size_t i = 0; i < q0.size(); ++i) {
    s.legs[i].q = q0[i];
    for (int j = 0; j < 3; ++j) s.legs[i].qdd[j] = -205.0 / 72 * q0[i][j];
  }
  for (int k = 1; k <= 4; ++k) {
    const auto qp = igm_newton(mech, pkmdyn::evaluate(tr, t + k * h), q0);
    const auto qm = igm_newton(mech, pkmdyn::evaluate(tr, t - k * h), q0);
    for (std::size_t i = 0; i < q0.size(); ++i)
      for (int j = 0; j < 3; ++j) {
        s.legs[i].qd[j] += d1[k - 1] * (qp[i][j] - qm[i][j]) / h;
        s.legs[i].qdd[j] += d2[k - 1] * (qp[i][j] + qm[i][j]);
      }
  }
  for (auto& l : s.legs)
    for (int j = 0; j < 3; ++j) l.qdd[j] /= h * h;
  return s;
}

}  // namespace

TEST_CASE("reference: a non-MEPaM mechanism: frames, assembly and power balance", "[reference][general]") {
  std::vector<std::array<double, 3>> q_home;
  const auto mech = odd_mechanism(q_home);
  mujoco_reference ref(mech);
  REQUIRE(ref.has_loop_constraints());
  CHECK(ref.mjcf().find("model=\"odd &lt;test&gt; &amp; co\"") != std::string::npos);
  const mjModel* m = ref.model();
  for (int e = 0; e < 3; ++e)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(m->eq_data[e * mjNEQDATA + 3 + k]) < 1e-13);
  CHECK(m->jnt_type[m->dof_jntid[ref.dof(1, 1)]] == mjJNT_SLIDE);

  // Body frames at random joint values.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  double worst_frame = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    pkmdyn::mechanism_state s;
    s.legs.resize(3);
    for (auto& l : s.legs) l.q = {u(rng), u(rng), 0.1 * u(rng)};
    s.platform.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    ref.set_state(s);
    const mjData* d = ref.data();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto T = leg_frames(mech.legs[i], s.legs[i].q);
      for (std::size_t j = 0; j < 3; ++j) {
        const int b = ref.body_id(i, j);
        const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
        const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
        worst_frame = std::max(worst_frame, (x - T[j].block<3, 1>(0, 3)).cwiseAbs().maxCoeff());
        worst_frame = std::max(worst_frame, (R - T[j].block<3, 3>(0, 0)).cwiseAbs().maxCoeff());
      }
    }
  }
  CHECK(worst_frame < 1e-14);

  // Power balance along a small motion about home.
  pkmdyn::trajectory_description tr;
  tr.duration = 10;
  tr.offset = *mech.home;
  tr.amplitude = {0.01, 0.008, 0.012, 0.1, 0.08, 0.12};
  tr.n = {2, 3, 4, 3, 2, 1};
  tr.phase = {0, 1, 2, 3, 4, 5};
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  const double h = 0.01;
  const int n = 41;
  Eigen::VectorXd power(n), dE(n);
  auto seed = igm_newton(mech, pkmdyn::evaluate(tr, 0.0), q_home);
  for (int k = 0; k < n; ++k) {
    const double t = 0.25 * k;
    const auto s = state_newton(mech, tr, t, seed);
    seed = {s.legs[0].q, s.legs[1].q, s.legs[2].q};
    power[k] = ref.inverse_dynamics(s).dot(active_rates(mech, s));
    CHECK(ref.residual() < 1e-12);
    double e = 0.0;
    for (int j = 1; j <= 4; ++j)
      e += d1[j - 1] * (ref.energy(state_newton(mech, tr, t + j * h, seed)) -
                        ref.energy(state_newton(mech, tr, t - j * h, seed)));
    dE[k] = e / h;
  }
  const double rel = max_abs(power - dE) / max_abs(power);
  std::printf("non-MEPaM mechanism: frames %.2e, power balance %.2e (max|P| = %.3e W)\n", worst_frame, rel,
              max_abs(power));
  CHECK(rel < 1e-9);
}

#ifdef PKMDYN_TEST_HAVE_LOADER
TEST_CASE("reference: configs/mepam.yaml gives the torques of the spec's MEPaM", "[reference][config]") {
  const auto loaded = pkmdyn::gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  const auto mech = mepam();
  mujoco_reference from_yaml(loaded), from_spec(mech);
  CHECK(from_yaml.has_loop_constraints());
  const auto tr = pkmdyn::paper_trajectory('A');
  double worst = 0.0;
  for (double t = 0.0; t <= 10.0; t += 0.5) {
    const auto s = state_at(mech, tr, t);
    const auto a = from_yaml.inverse_dynamics(s), b = from_spec.inverse_dynamics(s);
    worst = std::max(worst, (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-13);
}
#endif

namespace {

// Largest |got - want| of leg q, qd, qdd over a set of states, and of |want|.
struct completion_error {
  double dq = 0, dqd = 0, dqdd = 0, qd = 0, qdd = 0;
  void add(const pkmdyn::mechanism_state& got, const pkmdyn::mechanism_state& want) {
    REQUIRE(got.legs.size() == want.legs.size());
    for (std::size_t i = 0; i < got.legs.size(); ++i)
      for (int j = 0; j < 3; ++j) {
        dq = std::max(dq, std::abs(got.legs[i].q[j] - want.legs[i].q[j]));
        dqd = std::max(dqd, std::abs(got.legs[i].qd[j] - want.legs[i].qd[j]));
        dqdd = std::max(dqdd, std::abs(got.legs[i].qdd[j] - want.legs[i].qdd[j]));
        qd = std::max(qd, std::abs(want.legs[i].qd[j]));
        qdd = std::max(qdd, std::abs(want.legs[i].qdd[j]));
      }
  }
};

}  // namespace

TEST_CASE("reference: the leg state completed from the platform alone = the closed-form IGM and its differences",
          "[reference][completion]") {
  const auto mech = mepam();
  mujoco_reference ref(mech);
  // Trajectory A, and random trajectories of the same family about home (a
  // random state with its own finite differences).
  std::vector<std::pair<pkmdyn::trajectory_description, double>> cases;
  const auto a = pkmdyn::paper_trajectory('A');
  for (int k = 0; k <= 40; ++k) cases.push_back({a, 0.25 * k});
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    pkmdyn::trajectory_description tr = a;
    for (int c = 0; c < 6; ++c) {
      tr.offset[c] = a.offset[c] + 0.3 * a.amplitude[c] * u(rng);
      tr.amplitude[c] = 0.6 * a.amplitude[c] * u(rng);
      tr.n[c] = 1 + static_cast<int>(3 * (1 + u(rng)));
      tr.phase[c] = pi * u(rng);
    }
    cases.push_back({tr, 5 + 4 * u(rng)});
  }
  completion_error e;
  for (const auto& [tr, t] : cases) {
    const auto want = state_at(mech, tr, t);
    e.add(ref.complete_state(want.platform), want);
  }
  std::printf("completion vs closed-form IGM + differences (%zu states): q %.2e, qd %.2e, qdd %.2e (relative)\n",
              cases.size(), e.dq, e.dqd / e.qd, e.dqdd / e.qdd);
  // The differences (8th order, h = 0.01 s) are good to about 1e-12 in qd and
  // 1e-11 in qdd (the tip-on-vertex check above); the completion is exact.
  CHECK(e.dq < 1e-13);
  CHECK(e.dqd / e.qd < 1e-10);
  CHECK(e.dqdd / e.qdd < 1e-9);
  // Torques from the platform state alone equal those from the full state.
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const auto s = state_at(mech, a, 0.5 * k);
    const Eigen::Matrix<double, 6, 1> full = ref.inverse_dynamics(s), alone = ref.inverse_dynamics(s.platform);
    worst = std::max(worst, (full - alone).cwiseAbs().maxCoeff() / full.cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-9);
  // An unreachable platform state is refused with the leg named.
  pkmdyn::pose_coordinates far;
  far.x = {0, 0, 2.0, 0, 0, 0};
  try {
    ref.complete_state(pkmdyn::platform_state_from_coordinates(far));
    FAIL("an unreachable pose was completed");
  } catch (const pkmdyn::kinematics_error& err) {
    CHECK(err.kind == pkmdyn::kinematic_failure::unreachable);
    CHECK(std::string(err.what()).find("leg 1") != std::string::npos);
  }
}

#ifdef PKMDYN_TEST_HAVE_LOADER
namespace {

const std::string gough_stewart_config = std::string(PKMDYN_SOURCE_DIR) + "/configs/gough-stewart.yaml";

pkmdyn::trajectory_description gough_stewart_trajectory() {
  return pkmdyn::gen::load_trajectory(data_path("gough-stewart-traj.yaml"));
}

// Leg joint values of the U-P-S legs at home: both U angles 0 (general-legs.md
// section 4), the length |p + B_i - A_i|.
std::vector<std::array<double, 3>> gough_stewart_seed(const pkmdyn::mechanism_description& mech) {
  std::vector<std::array<double, 3>> q;
  for (std::size_t i = 0; i < mech.legs.size(); ++i) {
    const Eigen::Vector3d u0 = leg_frames(mech.legs[i], {0, 0, 0})[2].block<3, 1>(0, 3);
    const Eigen::Vector3d v = Eigen::Vector3d(0, 0, 0.45) + vec(mech.vertices[i]);
    q.push_back({0, 0, (v - u0).norm()});
  }
  return q;
}

}  // namespace

TEST_CASE("reference: Gough-Stewart, the massless U cross merged into the cylinder, frames and completion",
          "[reference][general][gough-stewart]") {
  const auto mech = pkmdyn::gen::load_mechanism(gough_stewart_config);
  REQUIRE(mech.legs.size() == 6);
  REQUIRE(mech.legs[0].bodies[0].massless());
  mujoco_reference ref(mech);
  REQUIRE(ref.has_loop_constraints());
  const mjModel* m = ref.model();
  // World, two bodies a leg (cylinder, rod), the platform; both U joints in the cylinder.
  CHECK(m->nbody == 1 + 6 * 2 + 1);
  CHECK(mj_name2id(m, mjOBJ_BODY, "leg1_link1") == -1);
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(ref.body_id(i, 0) == ref.body_id(i, 1));
    CHECK(ref.body_id(i, 1) != ref.body_id(i, 2));
  }
  // The bodies that exist sit on their KK frames, and the tip site on B_T_3 tip,
  // at random joint values.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_frame = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    pkmdyn::mechanism_state s;
    s.legs.resize(6);
    for (auto& l : s.legs) l.q = {u(rng), u(rng), 0.45 + 0.1 * u(rng)};
    s.platform.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    ref.set_state(s);
    const mjData* d = ref.data();
    for (std::size_t i = 0; i < 6; ++i) {
      const auto T = leg_frames(mech.legs[i], s.legs[i].q);
      for (std::size_t j = 1; j < 3; ++j) {
        const int b = ref.body_id(i, j);
        const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
        const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
        worst_frame = std::max(worst_frame, (x - T[j].block<3, 1>(0, 3)).cwiseAbs().maxCoeff());
        worst_frame = std::max(worst_frame, (R - T[j].block<3, 3>(0, 0)).cwiseAbs().maxCoeff());
      }
      const Eigen::Vector3d tip = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ref.tip_site(i));
      worst_frame = std::max(worst_frame, (tip - tip_point(mech.legs[i], T)).cwiseAbs().maxCoeff());
    }
  }
  std::printf("gough-stewart: merged body frames vs KK forward kinematics: %.2e\n", worst_frame);
  CHECK(worst_frame < 1e-14);

  // The completion along the trajectory against the test's Newton IGM and its
  // differences, on the branch of general-legs.md: U angles in (-pi/2, pi/2),
  // the spherical joint ahead of U (length > 0).
  const auto tr = gough_stewart_trajectory();
  auto seed = gough_stewart_seed(mech);
  completion_error e;
  for (int k = 0; k <= 24; ++k) {
    const double t = 0.25 * k;
    const auto want = state_newton(mech, tr, t, seed);
    seed.clear();
    for (const auto& l : want.legs) seed.push_back(l.q);
    const auto got = ref.complete_state(want.platform);
    e.add(got, want);
    for (const auto& l : got.legs) {
      CHECK(std::cos(l.q[0]) > 0);
      CHECK(std::cos(l.q[1]) > 0);
      CHECK(l.q[2] > 0);
    }
  }
  std::printf("gough-stewart: completion vs Newton IGM + differences: q %.2e, qd %.2e, qdd %.2e (relative)\n", e.dq,
              e.dqd / e.qd, e.dqdd / e.qdd);
  CHECK(e.dq < 1e-13);
  CHECK(e.dqd / e.qd < 1e-10);
  CHECK(e.dqdd / e.qdd < 1e-9);
}

TEST_CASE("reference: Gough-Stewart actuator forces match tests/data/gough-stewart.csv, with power balance",
          "[reference][general][gough-stewart]") {
  const auto mech = pkmdyn::gen::load_mechanism(gough_stewart_config);
  mujoco_reference ref(mech);
  const auto tr = gough_stewart_trajectory();
  const auto table = read_csv(data_path("gough-stewart.csv"));
  REQUIRE(table.rows.size() == static_cast<std::size_t>(tr.samples));
  const std::size_t n = table.rows.size();
  Eigen::MatrixXd got(n, 6), want(n, 6);
  for (std::size_t r = 0; r < n; ++r) {
    const double t = table.rows[r][table.column("t")];
    CHECK(t == Approx(tr.time(static_cast<int>(r))).margin(1e-12));
    const auto lambda = ref.inverse_dynamics(pkmdyn::evaluate(tr, t));
    for (int k = 0; k < 6; ++k) {
      got(r, k) = lambda[k];
      want(r, k) = table.rows[r][table.column("lambda" + std::to_string(k + 1) + "_3")];
    }
  }
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) worst = std::max(worst, max_abs(got.col(k) - want.col(k)) / max_abs(want.col(k)));
  std::printf("gough-stewart: reference vs gough-stewart.csv, worst lambda column %.2e\n", worst);
  CHECK(worst < 1e-10);  // the data's own program agrees with a second method to 1.7e-15

  // Power balance from the completed states: sum lambda l-dot = dE/dt.
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  const double h = 0.005;
  const int samples = 25;
  Eigen::VectorXd power(samples), dE(samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 0.25 * k;
    const auto s = ref.complete_state(pkmdyn::evaluate(tr, t));
    power[k] = ref.inverse_dynamics(s).dot(active_rates(mech, s));
    double de = 0.0;
    for (int j = 1; j <= 4; ++j)
      de += d1[j - 1] * (ref.energy(ref.complete_state(pkmdyn::evaluate(tr, t + j * h))) -
                         ref.energy(ref.complete_state(pkmdyn::evaluate(tr, t - j * h))));
    dE[k] = de / h;
  }
  const double rel = max_abs(power - dE) / max_abs(power);
  std::printf("gough-stewart: power balance %.2e (max|P| = %.3e W)\n", rel, max_abs(power));
  CHECK(rel < 1e-9);
}

TEST_CASE("reference: a tip offset moves the spherical joint, not the robot", "[reference][general][tip]") {
  // Gough-Stewart with frame 3 moved 0.1 m back along the prismatic axis: the
  // tip is then (0, 0, 0.1), the rod's parameters are about the new origin,
  // and the actuator forces are the same (the length variable is offset only).
  const auto mech = pkmdyn::gen::load_mechanism(gough_stewart_config);
  auto moved = mech;
  const double shift = 0.1;
  for (auto& leg : moved.legs) {
    leg.tip = {0, 0, shift};
    auto& rod = leg.bodies[2];
    const Eigen::Vector3d c = vec(rod.ms) / rod.m;
    const Eigen::Vector3d c2 = c + Eigen::Vector3d(0, 0, shift);
    auto about = [&](const Eigen::Vector3d& x) {
      return Eigen::Matrix3d(rod.m * (x.squaredNorm() * Eigen::Matrix3d::Identity() - x * x.transpose()));
    };
    const Eigen::Matrix3d J2 = rot(rod.J) - about(c) + about(c2);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) rod.J[3 * r + k] = J2(r, k);
    for (int k = 0; k < 3; ++k) rod.ms[k] = rod.m * c2[k];
    auto& range = *leg.joints[2].range;
    range = {range[0] - shift, range[1] - shift};
  }
  mujoco_reference a(mech), b(moved);
  CHECK(b.mjcf().find("<site name=\"leg1_tip\" pos=\"0 0 0.10000000000000001\"/>") != std::string::npos);
  const auto tr = gough_stewart_trajectory();
  double worst = 0.0, worst_q = 0.0;
  for (int k = 0; k <= 12; ++k) {
    const auto ps = pkmdyn::evaluate(tr, 0.5 * k);
    const auto sa = a.complete_state(ps), sb = b.complete_state(ps);
    for (std::size_t i = 0; i < 6; ++i) worst_q = std::max(worst_q, std::abs(sa.legs[i].q[2] - shift - sb.legs[i].q[2]));
    const Eigen::Matrix<double, 6, 1> la = a.inverse_dynamics(sa), lb = b.inverse_dynamics(sb);
    worst = std::max(worst, (la - lb).cwiseAbs().maxCoeff() / la.cwiseAbs().maxCoeff());
  }
  std::printf("tip offset 0.1 m: lengths differ by the offset to %.2e m, forces by %.2e\n", worst_q, worst);
  CHECK(worst_q < 1e-13);
  CHECK(worst < 1e-12);
}
#endif

#ifdef PKMDYN_TEST_HAVE_LOADER
TEST_CASE("reference: Hexa (6-RUS, tip on the rod, massless cross): frames, branch, completion, power balance",
          "[reference][general][hexa]") {
  const auto mech = pkmdyn::gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/hexa.yaml",
                                                pkmdyn::gen::leg_types::any);
  const auto tr = pkmdyn::gen::load_trajectory(std::string(PKMDYN_SOURCE_DIR) + "/configs/trajectories/hexa.yaml");
  mujoco_reference ref(mech);
  REQUIRE(ref.has_loop_constraints());
  const mjModel* m = ref.model();
  CHECK(m->nbody == 1 + 6 * 2 + 1);  // crank, rod (carrying both U joints), platform
  for (std::size_t i = 0; i < 6; ++i) CHECK(ref.body_id(i, 1) == ref.body_id(i, 2));
  // Frames at random joint values: crank and rod bodies on KK frames 1 and 3,
  // the tip site on B_T_3 tip.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst_frame = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    pkmdyn::mechanism_state s;
    s.legs.resize(6);
    for (auto& l : s.legs) l.q = {u(rng), u(rng), u(rng)};
    s.platform.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    ref.set_state(s);
    const mjData* d = ref.data();
    for (std::size_t i = 0; i < 6; ++i) {
      const auto T = leg_frames(mech.legs[i], s.legs[i].q);
      for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {
        const int b = ref.body_id(i, j);
        const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
        const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
        worst_frame = std::max(worst_frame, (x - T[j].block<3, 1>(0, 3)).cwiseAbs().maxCoeff());
        worst_frame = std::max(worst_frame, (R - T[j].block<3, 3>(0, 0)).cwiseAbs().maxCoeff());
      }
      const Eigen::Vector3d tip = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ref.tip_site(i));
      worst_frame = std::max(worst_frame, (tip - tip_point(mech.legs[i], T)).cwiseAbs().maxCoeff());
    }
  }
  CHECK(worst_frame < 1e-14);

  // Along the trajectory: the completion against the test's Newton IGM (seeded
  // with the reference's assembled home, then with the last solution) and its
  // differences, on the R-U branch (elbow 1: the knee z1 . ((C - O1) x (v - C)) > 0,
  // U's second angle in (-pi/2, pi/2)), cranks inside their range.
  std::vector<std::array<double, 3>> seed;
  for (const auto& l : ref.complete_state(pkmdyn::evaluate(tr, 0.0)).legs) seed.push_back(l.q);
  completion_error e;
  double crank_lo = 10, crank_hi = -10;
  static const double d1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  const double h = 0.005;
  const int samples = 21;
  Eigen::VectorXd power(samples), dE(samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 0.5 * k;
    const auto want = state_newton(mech, tr, t, seed, h);
    seed.clear();
    for (const auto& l : want.legs) seed.push_back(l.q);
    const auto got = ref.complete_state(want.platform);
    e.add(got, want);
    for (std::size_t i = 0; i < 6; ++i) {
      const auto T = leg_frames(mech.legs[i], got.legs[i].q);
      const Eigen::Vector3d z1 = T[0].block<3, 1>(0, 2), o1 = T[0].block<3, 1>(0, 3), c = T[1].block<3, 1>(0, 3);
      const Eigen::Vector3d v = tip_point(mech.legs[i], T);
      CHECK(z1.dot((c - o1).cross(v - c)) > 0);
      CHECK(std::cos(got.legs[i].q[2]) > 0);
      crank_lo = std::min(crank_lo, got.legs[i].q[0]);
      crank_hi = std::max(crank_hi, got.legs[i].q[0]);
    }
    power[k] = ref.inverse_dynamics(got).dot(active_rates(mech, got));
    double de = 0.0;
    for (int j = 1; j <= 4; ++j)
      de += d1[j - 1] * (ref.energy(ref.complete_state(pkmdyn::evaluate(tr, t + j * h))) -
                         ref.energy(ref.complete_state(pkmdyn::evaluate(tr, t - j * h))));
    dE[k] = de / h;
  }
  const double rel = max_abs(power - dE) / max_abs(power);
  std::printf("hexa: frames %.2e; completion q %.2e, qd %.2e, qdd %.2e; cranks in [%.3f, %.3f] rad; power %.2e\n",
              worst_frame, e.dq, e.dqd / e.qd, e.dqdd / e.qdd, crank_lo, crank_hi, rel);
  CHECK(e.dq < 1e-13);
  CHECK(e.dqd / e.qd < 1e-10);
  CHECK(e.dqdd / e.qdd < 1e-9);
  CHECK(crank_lo > -pi / 2);
  CHECK(crank_hi < pi / 2);
  CHECK(rel < 1e-9);
}
#endif
