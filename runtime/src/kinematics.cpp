// Numeric kinematics of the supported mechanism class; see kinematics.hpp.
#include "pkmdyn/kinematics.hpp"

#include "pkmdyn/legs/leg_type.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace pkmdyn::runtime {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double inf = std::numeric_limits<double>::infinity();
// |cos beta_b| up to 1 + this is rounding at the reach boundary (a singular pose,
// reported as such), not an unreachable one.
constexpr double reach_rounding = 1e-12;
// Structural zero / multiple of pi/2 of a KK angle, as the loader snaps them.
constexpr double angle_snap = 1e-12;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string leg_label(const mechanism_description& m, int leg) {
  std::string s = "leg " + std::to_string(leg + 1);
  const std::string& name = m.legs[static_cast<std::size_t>(leg)].name;
  if (!name.empty() && name != std::to_string(leg + 1)) s += " (\"" + name + "\")";
  return s;
}

const leg_description& leg_at(const mechanism_description& m, int leg) {
  if (leg < 0 || static_cast<std::size_t>(leg) >= m.legs.size()) {
    throw std::invalid_argument("kinematics: leg index " + std::to_string(leg) + " out of range (" +
                                std::to_string(m.legs.size()) + " legs)");
  }
  const leg_description& l = m.legs[static_cast<std::size_t>(leg)];
  if (l.joints.size() != 3) {
    throw std::invalid_argument("kinematics: leg " + std::to_string(leg + 1) + " has " +
                                std::to_string(l.joints.size()) + " joints (exactly three are supported)");
  }
  return l;
}

void check_vertices(const mechanism_description& m) {
  if (m.vertices.size() != m.legs.size()) {
    throw std::invalid_argument("kinematics: " + std::to_string(m.vertices.size()) + " platform vertices for " +
                                std::to_string(m.legs.size()) + " legs");
  }
}

// sin and cos of a KK angle; multiples of pi/2 exactly, so structural zeros stay zero.
void sin_cos(double a, double& s, double& c) {
  const double k = std::round(a / (pi / 2));
  if (std::abs(a - k * (pi / 2)) < angle_snap) {
    static const double S[4] = {0, 1, 0, -1}, C[4] = {1, 0, -1, 0};
    const long i = ((static_cast<long>(k) % 4) + 4) % 4;
    s = S[i];
    c = C[i];
    return;
  }
  s = std::sin(a);
  c = std::cos(a);
}


double wrap_angle(double a) { return std::remainder(a, 2 * pi); }

// Vertex of a leg from its (already computed) frames: B_T_3 tip.
Eigen::Vector3d vertex_of(const leg_description& l, const std::array<Eigen::Isometry3d, 3>& f) {
  return f[2] * to_vector(l.tip);
}

Eigen::Matrix3d jacobian_of(const leg_description& l, const std::array<Eigen::Isometry3d, 3>& f) {
  Eigen::Matrix3d J;
  const Eigen::Vector3d pv = vertex_of(l, f);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d z = f[k].linear().col(2);
    if (l.joints[k].type == joint_type::revolute)
      J.col(k) = z.cross(pv - f[k].translation());
    else
      J.col(k) = z;
  }
  return J;
}

double sigma_ratio(const Eigen::Matrix3d& J) {
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(J).singularValues();
  return s(0) > 0 ? s(2) / s(0) : 0.0;
}

// The leg types' formulas (legs/) on doubles: the checks throw.
struct numeric_ops {
  using scalar = double;
  const mechanism_description& m;
  double name(double x) { return x; }
  legs::vec<double> name(const legs::vec<double>& v) { return v; }
  double cos(const angle& a) {
    double s, c;
    sin_cos(a.value, s, c);
    return c;
  }
  double sin(const angle& a) {
    double s, c;
    sin_cos(a.value, s, c);
    return s;
  }
  double sqrt(double x) { return std::sqrt(x); }
  double atan2(double y, double x) { return std::atan2(y, x); }
  double angle(double value, double, double) { return value; }
  double inverse(double x) { return 1 / x; }
  // Ranges are fitted after the solve (fit_ranges), where angles may wrap.
  void check_range(double, const std::optional<std::array<double, 2>>&, int, int) {}
  double check_cosine(double c, int leg) {
    if (!(std::abs(c) <= 1 + reach_rounding)) {
      throw kinematics_error(kinematic_failure::unreachable, leg,
                             leg_label(m, leg) + ": pose unreachable: the vertex is out of the " +
                                 legs::type_name(*legs::type_of(m.legs[static_cast<std::size_t>(leg)])) +
                                 " leg's reach (a cosine of " + num(c) + " would be needed).");
    }
    return std::max(-1.0, std::min(1.0, c));
  }
};

Eigen::Vector3d closed_form(const mechanism_description& m, int leg, legs::leg_type type, const Eigen::Vector3d& vertex) {
  const leg_description& l = m.legs[static_cast<std::size_t>(leg)];
  numeric_ops o{m};
  std::array<double, 3> q = legs::inverse_geometry(type, o, l, to_array(vertex), leg);
  for (int k = 0; k < 3; ++k)
    if (l.joints[k].type == joint_type::revolute) q[k] = wrap_angle(q[k]);
  return {q[0], q[1], q[2]};
}

// Bring revolute values into their range by 2 pi if that helps; else out_of_range.
void fit_ranges(const mechanism_description& m, int leg, Eigen::Vector3d& q) {
  const leg_description& l = m.legs[static_cast<std::size_t>(leg)];
  for (int k = 0; k < 3; ++k) {
    const joint_description& j = l.joints[k];
    if (!j.range) continue;
    const double lo = (*j.range)[0], hi = (*j.range)[1];
    auto inside = [&](double v) { return v >= lo && v <= hi; };
    if (inside(q[k])) continue;
    if (j.type == joint_type::revolute) {
      if (inside(q[k] + 2 * pi)) {
        q[k] += 2 * pi;
        continue;
      }
      if (inside(q[k] - 2 * pi)) {
        q[k] -= 2 * pi;
        continue;
      }
    }
    const bool rev = j.type == joint_type::revolute;
    const char* unit = rev ? " rad" : " m";
    throw kinematics_error(kinematic_failure::out_of_range, leg,
                           leg_label(m, leg) + ": joint " + std::to_string(k + 1) + (rev ? " (R)" : " (P)") +
                               " outside its range: " + num(q[k]) + unit + " is not in [" + num(lo) + ", " +
                               num(hi) + "]" + unit + ".");
  }
}

void check_leg_singular(const mechanism_description& m, int leg, const Eigen::Vector3d& q) {
  const double ratio = leg_sigma_ratio(m, leg, q);
  if (ratio >= m.limits.leg_condition) return;
  std::string detail;
  const leg_description& l = m.legs[static_cast<std::size_t>(leg)];
  if (const auto type = legs::type_of(l))
    detail = std::string(" (") + legs::branch_text(*type) + " = " + num(legs::margins(*type, l, {q[0], q[1], q[2]}).branch) + ")";
  throw kinematics_error(kinematic_failure::leg_singular, leg,
                         leg_label(m, leg) + ": leg singular: sigma_min/sigma_max of J_3i = " + num(ratio) +
                             " is below the limit " + num(m.limits.leg_condition) + detail + ".");
}

Eigen::Vector3d vertex_target(const mechanism_description& m, int leg, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& p) {
  return p + R * to_vector(m.vertices[static_cast<std::size_t>(leg)]);
}

const Eigen::Vector3d* seed_of(const std::vector<Eigen::Vector3d>& seed, std::size_t i) {
  if (seed.empty()) return nullptr;
  if (i >= seed.size()) throw std::invalid_argument("kinematics: seed needs one entry per leg");
  return &seed[i];
}

}  // namespace

// --- conversions ---------------------------------------------------------------

Eigen::Matrix3d rotation_matrix(const std::array<double, 9>& a) {
  Eigen::Matrix3d R;
  R << a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8];
  return R;
}

std::array<double, 9> row_major(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

Eigen::Vector3d to_vector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d h;
  h << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return h;
}

// --- serial legs ---------------------------------------------------------------

Eigen::Isometry3d kk_transform(const joint_description& j, double q) {
  double sg, cg, sa, ca, st, ct;
  sin_cos(j.gamma.value, sg, cg);
  sin_cos(j.alpha.value, sa, ca);
  double r;
  if (j.type == joint_type::revolute) {
    st = std::sin(q);
    ct = std::cos(q);
    r = j.r;
  } else {
    sin_cos(j.theta.value, st, ct);
    r = q;
  }
  Eigen::Matrix3d Rg, Ra, Rt;
  Rg << cg, -sg, 0, sg, cg, 0, 0, 0, 1;
  Ra << 1, 0, 0, 0, ca, -sa, 0, sa, ca;
  Rt << ct, -st, 0, st, ct, 0, 0, 0, 1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Rg * Ra * Rt;
  // Rz(gamma) [(0,0,b) + Rx(alpha) (d, 0, r)]: Rz(theta) leaves (0,0,r) alone.
  T.translation() = Rg * Eigen::Vector3d(j.d, -sa * r, j.b + ca * r);
  return T;
}

std::array<Eigen::Isometry3d, 3> leg_frames(const mechanism_description& m, int leg, const Eigen::Vector3d& q) {
  const leg_description& l = leg_at(m, leg);
  std::array<Eigen::Isometry3d, 3> f;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 3; ++k) {
    T = T * kk_transform(l.joints[k], q[k]);
    f[k] = T;
  }
  return f;
}

Eigen::Vector3d leg_vertex(const mechanism_description& m, int leg, const Eigen::Vector3d& q) {
  return vertex_of(leg_at(m, leg), leg_frames(m, leg, q));
}

bool has_closed_form(const leg_description& l) { return legs::type_of(l).has_value(); }

Eigen::Vector3d leg_inverse_geometry_newton(const mechanism_description& m, int leg, const Eigen::Vector3d& vertex,
                                            const Eigen::Vector3d& seed) {
  const leg_description& l = leg_at(m, leg);
  double size = 1.0;  // m: scales the convergence test
  for (const auto& j : l.joints) size = std::max(size, std::abs(j.b) + std::abs(j.d) + std::abs(j.r));
  const double done = 1e-15 * size, accept = 1e-12 * size;

  Eigen::Vector3d q = seed;
  auto frames = leg_frames(m, leg, q);
  Eigen::Vector3d res = vertex_of(l, frames) - vertex;
  double norm = res.norm();
  double mu = -1;  // Levenberg-Marquardt damping; damping keeps singular seeds (q = 0) usable
  for (int it = 0; it < 200 && norm > done; ++it) {
    const Eigen::Matrix3d J = jacobian_of(l, frames);
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * res;
    if (mu < 0) mu = 1e-6 * JtJ.diagonal().maxCoeff();
    bool improved = false;
    for (int tries = 0; tries < 40; ++tries) {
      const Eigen::Vector3d dq = -(JtJ + mu * Eigen::Matrix3d::Identity()).ldlt().solve(g);
      const Eigen::Vector3d qn = q + dq;
      const auto fn = leg_frames(m, leg, qn);
      const Eigen::Vector3d rn = vertex_of(l, fn) - vertex;
      if (rn.norm() < norm) {
        q = qn;
        frames = fn;
        res = rn;
        norm = rn.norm();
        mu = std::max(mu * 0.1, 1e-30);
        improved = true;
        break;
      }
      mu *= 10;
    }
    if (!improved) break;  // stalled: at rounding level, or stuck
  }
  if (!(norm <= accept)) {
    throw kinematics_error(kinematic_failure::no_convergence, leg,
                           leg_label(m, leg) + ": inverse geometry did not converge (loop-closure residual " +
                               num(norm) + " m); the pose may be unreachable.");
  }
  for (int k = 0; k < 3; ++k)
    if (l.joints[k].type == joint_type::revolute) q[k] = wrap_angle(q[k]);
  return q;
}

Eigen::Vector3d leg_inverse_geometry(const mechanism_description& m, int leg, const Eigen::Vector3d& vertex,
                                     const Eigen::Vector3d* seed) {
  const leg_description& l = leg_at(m, leg);
  if (const auto type = legs::type_of(l)) return closed_form(m, leg, *type, vertex);
  return leg_inverse_geometry_newton(m, leg, vertex, seed ? *seed : Eigen::Vector3d::Zero());
}

Eigen::Matrix3d leg_jacobian(const mechanism_description& m, int leg, const Eigen::Vector3d& q) {
  return jacobian_of(leg_at(m, leg), leg_frames(m, leg, q));
}

Eigen::Vector3d leg_bias_acceleration(const mechanism_description& m, int leg, const Eigen::Vector3d& q,
                                      const Eigen::Vector3d& qd) {
  const leg_description& l = leg_at(m, leg);
  const auto f = leg_frames(m, leg, q);
  std::array<Eigen::Vector3d, 3> z, p, w, v;
  for (int k = 0; k < 3; ++k) {
    z[k] = f[k].linear().col(2);
    p[k] = f[k].translation();
  }
  auto revolute = [&](int k) { return l.joints[k].type == joint_type::revolute; };
  // Angular velocity of frame k and velocity of its origin (on axis k).
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (revolute(k)) omega += z[k] * qd[k];
    w[k] = omega;
    v[k].setZero();
    for (int j = 0; j <= k; ++j) v[k] += (revolute(j) ? Eigen::Vector3d(z[j].cross(p[k] - p[j])) : z[j]) * qd[j];
  }
  // The vertex B_T_3 tip and its velocity.
  const Eigen::Vector3d t = f[2].linear() * to_vector(l.tip);
  const Eigen::Vector3d pv = p[2] + t, vv = v[2] + w[2].cross(t);
  // d/dt of each Jacobian column, with dz_k/dt = omega_k x z_k.
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d zd = w[k].cross(z[k]);
    const Eigen::Vector3d dcol = revolute(k) ? Eigen::Vector3d(zd.cross(pv - p[k]) + z[k].cross(vv - v[k])) : zd;
    bias += dcol * qd[k];
  }
  return bias;
}

double leg_sigma_ratio(const mechanism_description& m, int leg, const Eigen::Vector3d& q) {
  return sigma_ratio(leg_jacobian(m, leg, q));
}

// --- closed loop -------------------------------------------------------------------

Eigen::Matrix<double, 3, 6> platform_jacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& b_i) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -hat(R * b_i);
  return J;
}

Eigen::Matrix<double, 6, 6> inverse_manipulator_jacobian(const mechanism_description& m, const Eigen::Matrix3d& R,
                                                         const std::vector<Eigen::Vector3d>& q) {
  check_vertices(m);
  if (q.size() != m.legs.size()) throw std::invalid_argument("kinematics: joint values needed for every leg");
  std::size_t active = 0;
  for (const auto& l : m.legs) active += l.active_count();
  if (active != 6) {
    throw std::invalid_argument("kinematics: the mechanism has " + std::to_string(active) +
                                " active joints (exactly six are supported)");
  }
  Eigen::Matrix<double, 6, 6> jm;
  int row = 0;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const int leg = static_cast<int>(i);
    const Eigen::Matrix<double, 3, 6> rows =
        leg_jacobian(m, leg, q[i]).partialPivLu().solve(platform_jacobian(R, to_vector(m.vertices[i])));
    for (int k = 0; k < 3; ++k)
      if (m.legs[i].joints[k].active) jm.row(row++) = rows.row(k);
  }
  return jm;
}

double parallel_condition_number(const mechanism_description& m, const Eigen::Matrix<double, 6, 6>& jm_inv) {
  Eigen::Matrix<double, 6, 6> s = jm_inv;
  s.rightCols<3>() /= m.length_scale();
  if (!s.allFinite()) return inf;
  // Singular values as square roots of the Gram matrix's eigenvalues: a
  // symmetric 6x6 eigensolve costs a fraction of a JacobiSVD, and resolves the
  // smallest one to about 1e-16 cond^2 relative, ample at the limits used (1e6).
  const Eigen::Matrix<double, 6, 6> gram = s * s.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(gram, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  return lo > 0 && hi > 0 ? std::sqrt(hi / lo) : inf;
}

std::vector<Eigen::Vector3d> legs_inverse_geometry(const mechanism_description& m, const Eigen::Matrix3d& R,
                                                   const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& seed) {
  check_vertices(m);
  std::vector<Eigen::Vector3d> q(m.legs.size());
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const int leg = static_cast<int>(i);
    q[i] = leg_inverse_geometry(m, leg, vertex_target(m, leg, R, p), seed_of(seed, i));
    fit_ranges(m, leg, q[i]);
    check_leg_singular(m, leg, q[i]);
  }
  return q;
}

std::vector<Eigen::Vector3d> inverse_geometry(const mechanism_description& m, const Eigen::Matrix3d& R,
                                              const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& seed) {
  const std::vector<Eigen::Vector3d> q = legs_inverse_geometry(m, R, p, seed);
  const double cond = parallel_condition_number(m, inverse_manipulator_jacobian(m, R, q));
  if (!(cond <= m.limits.parallel_condition)) {
    throw kinematics_error(kinematic_failure::parallel_singular, -1,
                           "parallel singular: the condition number of the scaled inverse manipulator Jacobian is " +
                               num(cond) + ", above the limit " + num(m.limits.parallel_condition) + ".");
  }
  return q;
}

std::vector<Eigen::Vector3d> inverse_geometry(const mechanism_description& m, const platform_state& s,
                                              const std::vector<Eigen::Vector3d>& seed) {
  return inverse_geometry(m, rotation_matrix(s.R), to_vector(s.p), seed);
}

mechanism_state solve_kinematics(const mechanism_description& m, const platform_state& s,
                                 const std::vector<Eigen::Vector3d>& seed) {
  const Eigen::Matrix3d R = rotation_matrix(s.R);
  const std::vector<Eigen::Vector3d> q = inverse_geometry(m, R, to_vector(s.p), seed);
  const Eigen::Vector3d v = to_vector(s.v), w = to_vector(s.omega);
  const Eigen::Vector3d vd = to_vector(s.vdot), wd = to_vector(s.omegadot);
  mechanism_state out;
  out.platform = s;
  out.legs.resize(m.legs.size());
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const int leg = static_cast<int>(i);
    const Eigen::Vector3d rho = R * to_vector(m.vertices[i]);
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(leg_jacobian(m, leg, q[i]));
    const Eigen::Vector3d qd = lu.solve(v + w.cross(rho));
    const Eigen::Vector3d a = vd + wd.cross(rho) + w.cross(w.cross(rho));
    const Eigen::Vector3d qdd = lu.solve(a - leg_bias_acceleration(m, leg, q[i], qd));
    out.legs[i].q = to_array(q[i]);
    out.legs[i].qd = to_array(qd);
    out.legs[i].qdd = to_array(qdd);
  }
  return out;
}

kinematic_margins margins(const mechanism_description& m, const platform_state& s,
                          const std::vector<Eigen::Vector3d>& seed) {
  check_vertices(m);
  const Eigen::Matrix3d R = rotation_matrix(s.R);
  const Eigen::Vector3d p = to_vector(s.p);
  kinematic_margins k{inf, inf, inf, inf};
  std::vector<Eigen::Vector3d> q(m.legs.size());
  bool singular_leg = false;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const int leg = static_cast<int>(i);
    q[i] = leg_inverse_geometry(m, leg, vertex_target(m, leg, R, p), seed_of(seed, i));
    if (const auto type = legs::type_of(m.legs[i])) {
      const legs::leg_margins g = legs::margins(*type, m.legs[i], {q[i][0], q[i][1], q[i][2]});
      k.reach_margin = std::min(k.reach_margin, g.reach);
      k.branch_margin = std::min(k.branch_margin, g.branch);
    }
    const double ratio = leg_sigma_ratio(m, leg, q[i]);
    singular_leg = singular_leg || !(ratio > 0);
    k.min_leg_sigma_ratio = std::min(k.min_leg_sigma_ratio, ratio);
  }
  k.jm_condition = singular_leg ? inf : parallel_condition_number(m, inverse_manipulator_jacobian(m, R, q));
  return k;
}

mechanism_state finite_difference_state(const mechanism_description& m, const trajectory_description& tr, double t,
                                        double h, const std::vector<Eigen::Vector3d>& seed) {
  // 8th-order central stencils, offsets 1..4 (offset 0 for the second derivative).
  static const double c1[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  static const double c2[5] = {-205.0 / 72, 8.0 / 5, -1.0 / 5, 8.0 / 315, -1.0 / 560};
  const platform_state s0 = evaluate(tr, t);
  const std::vector<Eigen::Vector3d> q0 = inverse_geometry(m, s0, seed);
  const std::size_t n = m.legs.size();
  std::vector<Eigen::Vector3d> qd(n, Eigen::Vector3d::Zero()), qdd(n);
  for (std::size_t i = 0; i < n; ++i) qdd[i] = c2[0] * q0[i];
  for (int k = 1; k <= 4; ++k) {
    for (int sign : {1, -1}) {
      const platform_state s = evaluate(tr, t + sign * k * h);
      const Eigen::Matrix3d R = rotation_matrix(s.R);
      const Eigen::Vector3d p = to_vector(s.p);
      for (std::size_t i = 0; i < n; ++i) {
        const int leg = static_cast<int>(i);
        Eigen::Vector3d q = leg_inverse_geometry(m, leg, vertex_target(m, leg, R, p), &q0[i]);
        for (int j = 0; j < 3; ++j)
          if (m.legs[i].joints[j].type == joint_type::revolute)
            q[j] += 2 * pi * std::round((q0[i][j] - q[j]) / (2 * pi));
        qd[i] += sign * c1[k - 1] * q;
        qdd[i] += c2[k] * q;
      }
    }
  }
  mechanism_state out;
  out.platform = s0;
  out.legs.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.legs[i].q = to_array(q0[i]);
    out.legs[i].qd = to_array(qd[i] / h);
    out.legs[i].qdd = to_array(qdd[i] / (h * h));
  }
  return out;
}

}  // namespace pkmdyn::runtime
