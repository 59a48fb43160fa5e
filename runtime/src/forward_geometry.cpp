// Direct geometric model by Newton iterations on the loop closure; see forward_geometry.hpp.
#include "pkmdyn/forward_geometry.hpp"

#include "pkmdyn/legs/leg_type.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "pkmdyn/kinematics.hpp"

namespace pkmdyn::runtime {

namespace {

using vector6 = Eigen::Matrix<double, 6, 1>;

constexpr double pi = 3.14159265358979323846;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// (-pi, pi]: a revolute residual is the shortest way round.
double wrap(double a) {
  a = std::remainder(a, 2 * pi);
  return a <= -pi ? a + 2 * pi : a;
}

void check_active(const mechanism_description& m) {
  std::size_t active = 0;
  for (const auto& l : m.legs) active += l.active_count();
  if (active != 6) {
    throw std::invalid_argument("forward geometry: the mechanism has " + std::to_string(active) +
                                " active joints (exactly six are supported)");
  }
}

// The description with each closed-form leg's elbow set to the seed's branch, so
// that inverse_geometry (which reads leg.elbow) stays on it.
mechanism_description on_seed_branches(const mechanism_description& m, const std::vector<Eigen::Vector3d>& q_seed) {
  mechanism_description b = m;
  if (q_seed.empty()) return b;
  if (q_seed.size() != m.legs.size()) {
    throw std::invalid_argument("forward geometry: q_seed has " + std::to_string(q_seed.size()) +
                                " legs, the mechanism " + std::to_string(m.legs.size()));
  }
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto type = legs::type_of(m.legs[i]);
    if (!type || !legs::takes_elbow(*type)) continue;
    const std::array<double, 3> q{q_seed[i][0], q_seed[i][1], q_seed[i][2]};
    // Where the branches meet the leg is singular: the IGM refuses it anyway.
    if (legs::margins(*type, m.legs[i], q).branch != 0) b.legs[i].elbow = legs::branch_of(*type, m.legs[i], q);
  }
  return b;
}

// The loop closure at one pose: leg joint values and the active residual.
struct closure {
  std::vector<Eigen::Vector3d> q;
  vector6 r;           // q_active - q_A(IGM), revolute entries wrapped (rad or m)
  double norm = 0.0;   // max |r_k|, prismatic entries divided by the length scale
};

// Throws whatever inverse_geometry throws at (R, p); without `parallel_check`,
// whatever legs_inverse_geometry throws (the trial steps: the pose the
// iterations end on is checked once, which saves an SVD per trial).
closure close_loops(const mechanism_description& m, const vector6& target, const Eigen::Matrix3d& R,
                    const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& seed, bool parallel_check) {
  closure c;
  c.q = parallel_check ? inverse_geometry(m, R, p, seed) : legs_inverse_geometry(m, R, p, seed);
  const double scale = m.length_scale();
  int k = 0;
  c.norm = 0.0;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      const joint_description& jd = m.legs[i].joints[static_cast<std::size_t>(j)];
      if (!jd.active) continue;
      const double d = target[k] - c.q[i][j];
      const bool rev = jd.type == joint_type::revolute;
      c.r[k] = rev ? wrap(d) : d;
      c.norm = std::max(c.norm, std::abs(c.r[k]) / (rev ? 1.0 : scale));
      ++k;
    }
  }
  return c;
}

std::vector<int> elbows(const mechanism_description& m, const std::vector<Eigen::Vector3d>& q) {
  std::vector<int> e(m.legs.size(), 0);
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    if (const auto type = legs::type_of(m.legs[i])) e[i] = legs::branch_of(*type, m.legs[i], {q[i][0], q[i][1], q[i][2]});
  return e;
}

Eigen::Matrix3d orthonormalised(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return q.toRotationMatrix();
}

}  // namespace

vector6 active_joints(const mechanism_description& m, const std::vector<Eigen::Vector3d>& q) {
  check_active(m);
  if (q.size() != m.legs.size()) throw std::invalid_argument("active_joints: joint values needed for every leg");
  vector6 a;
  int k = 0;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    for (int j = 0; j < 3; ++j)
      if (m.legs[i].joints[static_cast<std::size_t>(j)].active) a[k++] = q[i][j];
  return a;
}

forward_geometry_result forward_geometry(const mechanism_description& m, const vector6& q_active,
                                         const Eigen::Matrix3d& R_seed, const Eigen::Vector3d& p_seed,
                                         const std::vector<Eigen::Vector3d>& q_seed,
                                         const forward_geometry_options& options) {
  check_active(m);
  if (!q_active.allFinite()) throw std::invalid_argument("forward geometry: active joint values are not finite");
  if (!R_seed.allFinite() || !p_seed.allFinite())
    throw std::invalid_argument("forward geometry: the seed pose (R, p) is not finite");
  for (const auto& qi : q_seed)
    if (!qi.allFinite()) throw std::invalid_argument("forward geometry: the seed joint values are not finite");
  const mechanism_description mb = on_seed_branches(m, q_seed);
  const double scale = m.length_scale();

  Eigen::Matrix3d R = orthonormalised(R_seed);
  Eigen::Vector3d p = p_seed;
  closure c;
  try {
    c = close_loops(mb, q_active, R, p, q_seed, true);
  } catch (const kinematics_error& e) {
    throw kinematics_error(e.kind, e.leg, std::string("forward geometry: seed pose: ") + e.what());
  }

  int it = 0;
  double last_step = 0.0;
  // Written so that a NaN residual iterates (and fails) rather than passing as converged.
  for (; !(c.norm <= options.tolerance); ++it) {
    if (it == options.max_iterations || !std::isfinite(c.norm)) {
      throw kinematics_error(kinematic_failure::no_convergence, -1,
                             "forward geometry did not converge in " + std::to_string(it) +
                                 " iterations: active-joint residual " + num(c.norm) + " (tolerance " +
                                 num(options.tolerance) + "), last step " + num(last_step) +
                                 "; the seed may be too far or the target unreachable.");
    }
    const Eigen::Matrix<double, 6, 6> jm_inv = inverse_manipulator_jacobian(mb, R, c.q);
    // inverse_geometry has bounded cond(J_M^-1) at this pose: the QR solve is well posed.
    vector6 t = jm_inv.colPivHouseholderQr().solve(c.r);
    const double size = std::max(t.head<3>().norm() / scale, t.tail<3>().norm());
    // The pose is within about one Newton step of the solution: once that is at
    // rounding level, further steps only stir the IGM's rounding noise.
    last_step = size;
    if (size <= options.step_tolerance) break;
    if (size > options.max_step) t *= options.max_step / size;

    bool accepted = false, only_singular = true;
    std::string last_failure = "the residual grew";
    double alpha = 1.0;
    for (int h = 0; h <= options.max_halvings && !accepted; ++h, alpha *= 0.5) {
      const Eigen::Vector3d w = alpha * t.tail<3>();
      const double angle = w.norm();
      Eigen::Matrix3d Rn = R;
      if (angle > 0) Rn = orthonormalised(Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R);
      const Eigen::Vector3d pn = p + alpha * t.head<3>();
      try {
        closure cn = close_loops(mb, q_active, Rn, pn, c.q, false);
        only_singular = false;
        if (cn.norm < c.norm) {
          R = Rn;
          p = pn;
          c = std::move(cn);
          accepted = true;
        }
      } catch (const kinematics_error& e) {
        only_singular = only_singular && e.kind == kinematic_failure::parallel_singular;
        last_failure = e.what();
      }
    }
    if (!accepted) {
      const kinematic_failure kind =
          only_singular ? kinematic_failure::parallel_singular : kinematic_failure::no_convergence;
      throw kinematics_error(kind, -1,
                             "forward geometry stalled at iteration " + std::to_string(it + 1) +
                                 ": no step of " + std::to_string(options.max_halvings + 1) +
                                 " halvings reduces the active-joint residual " + num(c.norm) + " (tolerance " +
                                 num(options.tolerance) + ", Newton step " + num(last_step) +
                                 "); last trial: " + last_failure);
    }
  }

  if (it > 0) {
    const double cond = parallel_condition_number(mb, inverse_manipulator_jacobian(mb, R, c.q));
    if (!(cond <= m.limits.parallel_condition))
      throw kinematics_error(kinematic_failure::parallel_singular, -1,
                             "forward geometry: the solution is parallel singular: the condition number of the "
                             "scaled inverse manipulator Jacobian is " +
                                 num(cond) + ", above the limit " + num(m.limits.parallel_condition) + ".");
  }
  forward_geometry_result out;
  out.R = R;
  out.p = p;
  out.q = c.q;
  out.elbow = elbows(m, c.q);
  out.iterations = it;
  out.residual = c.norm;
  out.step = last_step;
  return out;
}

forward_geometry_result forward_geometry(const mechanism_description& m, const vector6& q_active,
                                         const forward_geometry_result& previous,
                                         const forward_geometry_options& options) {
  return forward_geometry(m, q_active, previous.R, previous.p, previous.q, options);
}

vector6 platform_twist(const mechanism_description& m, const Eigen::Matrix3d& R,
                       const std::vector<Eigen::Vector3d>& q_legs, const vector6& qd_active) {
  const Eigen::Matrix<double, 6, 6> jm_inv = inverse_manipulator_jacobian(m, R, q_legs);
  const double cond = parallel_condition_number(m, jm_inv);
  if (!(cond <= m.limits.parallel_condition)) {
    throw kinematics_error(kinematic_failure::parallel_singular, -1,
                           "platform twist: parallel singular: the condition number of the scaled inverse "
                           "manipulator Jacobian is " + num(cond) + ", above the limit " +
                               num(m.limits.parallel_condition) + ".");
  }
  return jm_inv.colPivHouseholderQr().solve(qd_active);
}

}  // namespace pkmdyn::runtime
