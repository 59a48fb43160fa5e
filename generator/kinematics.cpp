#include "pkmdyn/generator/kinematics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pkmdyn/errors.hpp"

namespace pkmdyn::gen {

using namespace GiNaC;

leg_frames leg_geometry(program& p, const sym_leg& leg, const joint_values& q) {
  leg_frames f;
  for (int j = 0; j < 3; ++j) {
    f.local[j] = joint_transform(p, leg.joints[j], q[j]);
    if (j == 0) {
      f.B_R[0] = f.local[0].R;
      f.r_B[0] = f.local[0].p;
    } else {
      f.B_R[j] = p.name(mul(f.B_R[j - 1], f.local[j].R));
      f.r_B[j] = p.name(f.r_B[j - 1] + p.name(mul(f.B_R[j - 1], f.local[j].p)));
    }
  }
  return f;
}

vec3 child_origin_acceleration(program& p, const body_motion& parent, const vec3& r) {
  const vec3 wr = p.name(cross(parent.w, r));
  const vec3 u = p.name(cross(parent.wd, r) + cross(parent.w, wr));
  return p.name(parent.vd + u);
}

std::array<body_motion, 3> leg_motion(program& p, const sym_leg& leg, const leg_frames& f, const joint_values& qd,
                                      const joint_values& qdd, const vec3& base_vd) {
  std::array<body_motion, 3> out;
  body_motion prev{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, base_vd};
  for (int j = 0; j < 3; ++j) {
    const mat3& R = f.local[j].R;
    const vec3& r = f.local[j].p;
    const bool revolute = leg.joints[j].type == joint_type::revolute;
    const vec3 z_qd = {0, 0, qd[j]}, z_qdd = {0, 0, qdd[j]};
    body_motion b;
    const vec3 w_in = p.name(mul_t(R, prev.w));  // antecedent's rate in this frame
    const vec3 wr = p.name(cross(prev.w, r));
    const vec3 v_base = p.name(mul_t(R, prev.v + wr));
    const vec3 vd_base = p.name(mul_t(R, child_origin_acceleration(p, prev, r)));
    const vec3 wd_base = p.name(mul_t(R, prev.wd));
    if (revolute) {
      b.w = p.name(w_in + z_qd);
      b.wd = p.name(wd_base + z_qdd + cross(w_in, z_qd));
      b.v = v_base;
      b.vd = vd_base;
    } else {
      b.w = w_in;
      b.wd = wd_base;
      b.v = p.name(v_base + z_qd);
      b.vd = p.name(vd_base + z_qdd + ex(2) * cross(w_in, z_qd));
    }
    out[j] = b;
    prev = b;
  }
  return out;
}

namespace {

// B_R_3 tip: the vertex relative to frame 3's origin, in B (zero without a tip).
vec3 tip_offset(program& p, const sym_leg& leg, const mat3& B_R_3) {
  return leg.has_tip() ? p.name(mul(B_R_3, leg.tip)) : vec3{0, 0, 0};
}

}  // namespace

mat3 leg_jacobian(program& p, const sym_leg& leg, const leg_frames& f) {
  mat3 J;
  const vec3 tip = tip_offset(p, leg, f.B_R[2]);
  for (int k = 0; k < 3; ++k) {
    const vec3 z = column(f.B_R[k], 2);
    vec3 c = z;
    if (leg.joints[k].type == joint_type::revolute) {
      // vertex - r_k as the sum of the links beyond k (the terms leg_geometry
      // named) and the tip, not as a difference of origins whose common part
      // would not cancel.
      vec3 d = tip;
      for (int j = k + 1; j < 3; ++j) d = d + p.name(mul(f.B_R[j - 1], f.local[j].p));
      c = p.name(cross(z, p.name(d)));
    }
    for (int i = 0; i < 3; ++i) J[3 * i + k] = c[i];
  }
  return J;
}

axis_jacobian leg_jacobian_in_axis_frame(program& p, const sym_leg& leg, const joint_values& q) {
  sym_leg in_a = leg;
  sym_joint& j0 = in_a.joints.at(0);
  const ex cg = cos(j0.gamma), sg = sin(j0.gamma), ca = cos(j0.alpha), sa = sin(j0.alpha);
  axis_jacobian a;
  a.B_R_A = mul(mat3{cg, -sg, 0, sg, cg, 0, 0, 0, 1}, mat3{1, 0, 0, 0, ca, -sa, 0, sa, ca});
  // The first joint seen from A; its offsets b, d move every origin alike and
  // drop out of the columns.
  j0.gamma = 0;
  j0.alpha = 0;
  j0.b = 0;
  j0.d = 0;
  a.J = leg_jacobian(p, in_a, leg_geometry(p, in_a, q));
  return a;
}

leg_inverse invert_leg_jacobian_in_axis_frame(program& p, const sym_leg& leg, const joint_values& q,
                                              std::optional<guard_threshold> threshold, int leg_index) {
  const axis_jacobian a = leg_jacobian_in_axis_frame(p, leg, q);
  leg_inverse inv = invert_leg_jacobian(p, a.J, threshold, leg_index);
  // J_3i^-1 = J_A^-1 B_R_A^T: rows into B.
  for (auto& row : inv.rows) row = p.name(mul(a.B_R_A, row));
  return inv;
}

leg_inverse invert_leg_jacobian(program& p, const mat3& J, std::optional<guard_threshold> threshold, int leg,
                                const ex* inv_det) {
  const vec3 c1 = column(J, 0), c2 = column(J, 1), c3 = column(J, 2);
  const vec3 a1 = p.name(cross(c2, c3)), a2 = p.name(cross(c3, c1)), a3 = p.name(cross(c1, c2));
  leg_inverse inv;
  if (inv_det) {
    inv.inv_det = *inv_det;
  } else {
    inv.det = p.name(dot(c1, a1));
    // Zero as an expression: no pose moves the spherical joint in all three
    // directions (a structural singularity of the config, not of a state).
    if (inv.det.is_zero())
      throw input_error("leg " + std::to_string(leg + 1) +
                        " is singular in every pose: det J_3i is identically zero (its joints cannot move the "
                        "spherical joint in three independent directions)");
    inv.inv_det = p.name(pow(inv.det, -1));
    if (threshold)
      p.guard(inv.det, true, *threshold, status_leg_singular,
              "leg " + std::to_string(leg + 1) + " singular: det J_3i is zero", true, inv.inv_det);
  }
  inv.rows = {p.name(inv.inv_det * a1), p.name(inv.inv_det * a2), p.name(inv.inv_det * a3)};
  return inv;
}

vec3 vertex_offset(program& p, const platform_motion& m, const sym_leg& leg) { return p.name(mul(m.R, leg.vertex)); }

std::array<ex, 6> platform_row(program& p, const vec3& r, const vec3& rho) {
  const vec3 a = p.name(cross(rho, r));
  return {r[0], r[1], r[2], a[0], a[1], a[2]};
}

std::vector<ex> inverse_manipulator_jacobian(program& p, const sym_mechanism& m, const std::vector<leg_inverse>& inv,
                                             const std::vector<vec3>& rho) {
  std::vector<ex> A;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (m.legs[i].joints[k].active) {
        auto row = platform_row(p, inv[i].rows[k], rho[i]);
        A.insert(A.end(), row.begin(), row.end());
      }
  if (A.size() != 36) throw std::logic_error("inverse_manipulator_jacobian: the mechanism needs six active joints");
  return A;
}

namespace {

// The leg types' formulas (legs/) on the program's expressions: each step a
// temporary, the checks guards of the generated code.
struct symbolic_ops {
  using scalar = ex;
  program& p;
  ex name(const ex& e) { return p.name(e); }
  vec3 name(const vec3& v) { return p.name(v); }
  ex cos(const ex& a) { return GiNaC::cos(a); }
  ex sin(const ex& a) { return GiNaC::sin(a); }
  ex sqrt(const ex& x) { return GiNaC::sqrt(x); }
  ex atan2(const ex& y, const ex& x) { return GiNaC::atan2(y, x); }
  // The joint transforms take the closed-form sine and cosine (no sin/cos call).
  ex angle(const ex& value, const ex& sine, const ex& cosine) {
    p.set_sin_cos(value, sine, cosine);
    return value;
  }
  ex inverse(const ex& x) { return pow(x, -1); }
  // A revolute value comes from atan2, in (-pi, pi]: its range is checked there.
  void check_range(const ex& value, const std::optional<std::array<double, 2>>& range, int leg, int joint) {
    if (!range) return;
    const std::string why = "leg " + std::to_string(leg + 1) + ": joint " + std::to_string(joint + 1) +
                            " is outside its range";
    p.guard(value, true, (*range)[0], status_out_of_range, why, false);
    p.guard(value, false, (*range)[1], status_out_of_range, why, false);
  }
  ex check_cosine(const ex& c, int leg) {
    p.guard(c, false, 1.0, status_unreachable, "leg " + std::to_string(leg + 1) + " cannot reach the vertex");
    return c;
  }
};

}  // namespace

bool has_closed_form_igm(const sym_leg& leg) { return leg.type.has_value(); }

joint_values leg_inverse_geometry(program& p, const sym_leg& leg, const vec3& vertex_B, int leg_index) {
  if (!leg.type)
    throw std::logic_error("leg " + std::to_string(leg_index + 1) +
                           " has no leg type: the loader refuses such legs, so this is a caller's error");
  symbolic_ops o{p};
  return legs::inverse_geometry(*leg.type, o, leg, vertex_B, leg_index);
}

lu_factors lu_factor(program& p, const std::vector<ex>& B, const pivot_order& order, bool guard) {
  lu_factors f;
  f.B = B;
  f.s2 = pow(number(order.length_scale), -2);
  std::vector<ex> M(36);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) {
      ex lin = 0, ang = 0;
      for (int k = 0; k < 3; ++k) {
        lin += B[6 * i + k] * B[6 * j + k];
        ang += B[6 * i + k + 3] * B[6 * j + k + 3];
      }
      M[6 * i + j] = p.name(lin + f.s2 * p.name(ang));
    }
  const ldlt_guard g{order.threshold, status_parallel_singular,
                     "parallel singularity: J_M^-1 loses rank (Gram matrix of J_M^-1)", gram_pivot_relative};
  f.gram = ldlt_factor(p, M, guard ? &g : nullptr);
  return f;
}

std::array<ex, 6> lu_solve(program& p, const lu_factors& f, const std::array<ex, 6>& y) {
  // B^T x = y  <=>  (B S^2 B^T) x = B S^2 y.
  std::array<ex, 6> w;
  for (int i = 0; i < 6; ++i) {
    ex lin = 0, ang = 0;
    for (int k = 0; k < 3; ++k) {
      lin += f.B[6 * i + k] * y[k];
      ang += f.B[6 * i + k + 3] * y[k + 3];
    }
    w[i] = p.name(lin + f.s2 * p.name(ang));
  }
  return ldlt_solve(p, f.gram, w);
}

std::array<ex, 6> lu_solve_direct(program& p, const lu_factors& f, const std::array<ex, 6>& y) {
  // B x = y  <=>  x = S^2 B^T (B S^2 B^T)^-1 y.
  const std::array<ex, 6> z = ldlt_solve(p, f.gram, y);
  std::array<ex, 6> x;
  for (int i = 0; i < 6; ++i) {
    ex s = 0;
    for (int k = 0; k < 6; ++k) s += f.B[6 * k + i] * z[k];
    x[i] = p.name(i < 3 ? s : f.s2 * p.name(s));
  }
  return x;
}

std::vector<ex> transpose6(const std::vector<ex>& A) {
  std::vector<ex> T(36);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) T[6 * j + i] = A[6 * i + j];
  return T;
}

pivot_order choose_pivots(const std::vector<double>& B, double parallel_condition, double length_scale) {
  std::vector<double> M(36, 0.0);
  const double s2 = 1.0 / (length_scale * length_scale);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) M[6 * i + j] += B[6 * i + k] * B[6 * j + k] * (k < 3 ? 1.0 : s2);
  pivot_order o;
  o.length_scale = length_scale;
  const std::array<double, 6> d = ldlt_pivots(M);
  for (int j = 0; j < 6; ++j)
    o.threshold[j] = {std::fabs(d[j]) / (parallel_condition * parallel_condition), std::fabs(d[j])};
  return o;
}

}  // namespace pkmdyn::gen

namespace pkmdyn::gen {

std::array<ex, 6> declare_wrench_input(program& p) {
  auto wr = p.input("wrench", 6,
                    "external wrench on the platform from its environment, in B: force (N), then moment about "
                    "P's origin (N m)");
  std::array<ex, 6> w;
  for (int k = 0; k < 6; ++k) {
    w[k] = wr[k];
    p.set_constant(wr[k]);
  }
  return w;
}

platform_motion declare_platform_inputs(program& p, platform_inputs what, std::array<ex, 6>* wrench) {
  platform_motion m;
  auto R = p.input("R", 9, "B_R_P, orientation of the platform frame P in B, row-major (1)");
  auto pos = p.input("p", 3, "origin of P in B (m)");
  for (int k = 0; k < 9; ++k) m.R[k] = R[k];
  for (int k = 0; k < 3; ++k) m.p[k] = pos[k];
  if (what == platform_inputs::pose) return m;
  auto v = p.input("v", 3, "velocity of P's origin, in B (m/s)");
  auto w = p.input("omega", 3, "angular velocity of the platform, in B (rad/s)");
  for (int k = 0; k < 3; ++k) {
    m.v[k] = v[k];
    m.w[k] = w[k];
    m.vd[k] = 0;
    m.wd[k] = 0;
  }
  if (what == platform_inputs::pose_twist_acceleration) {
    auto vd = p.input("vdot", 3, "acceleration of P's origin, in B (m/s^2)");
    auto wd = p.input("omegadot", 3, "angular acceleration of the platform, in B (rad/s^2)");
    for (int k = 0; k < 3; ++k) {
      m.vd[k] = vd[k];
      m.wd[k] = wd[k];
    }
  }
  if (wrench) *wrench = declare_wrench_input(p);
  // d/dt B_R_P = hat(omega) B_R_P.
  for (int c = 0; c < 3; ++c) {
    const vec3 col = column(m.R, c);
    const vec3 d = cross(m.w, col);
    for (int r = 0; r < 3; ++r) p.set_derivative(m.R[3 * r + c], d[r]);
  }
  for (int k = 0; k < 3; ++k) {
    p.set_derivative(m.p[k], m.v[k]);
    p.set_derivative(m.v[k], m.vd[k]);
    p.set_derivative(m.w[k], m.wd[k]);
  }
  return m;
}

mechanism_motion declare_motion_inputs(program& p, std::size_t legs, bool rates, bool wrench) {
  mechanism_motion x;
  const std::size_t n = 3 * legs;
  auto q = p.input("q", n, "joint positions, leg by leg in KK order (rad for R, m for P)");
  std::vector<ex> qd(n, 0), qdd(n, 0);
  if (rates) {
    qd = p.input("qd", n, "joint rates, same order (rad/s, m/s)");
    qdd = p.input("qdd", n, "joint accelerations, same order (rad/s^2, m/s^2)");
  }
  for (std::size_t i = 0; i < legs; ++i) {
    joint_values a, b, c;
    for (int k = 0; k < 3; ++k) {
      a[k] = q[3 * i + k];
      b[k] = qd[3 * i + k];
      c[k] = qdd[3 * i + k];
      if (!rates) continue;
      p.set_derivative(a[k], b[k]);
      p.set_derivative(b[k], c[k]);
    }
    x.q.push_back(a);
    x.qd.push_back(b);
    x.qdd.push_back(c);
  }
  x.wrench = {0, 0, 0, 0, 0, 0};
  x.platform = declare_platform_inputs(p, rates ? platform_inputs::pose_twist_acceleration : platform_inputs::pose,
                                       rates && wrench ? &x.wrench : nullptr);
  return x;
}

solved_kinematics solve_kinematics(program& p, const sym_mechanism& m, const platform_motion& x,
                                   const std::array<ex, 6>& wrench, const reference_values& ref) {
  solved_kinematics s;
  s.motion.platform = x;
  s.motion.wrench = wrench;
  const vec3 zero = {0, 0, 0};
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    const vec3 rho = vertex_offset(p, x, leg);
    s.rho.push_back(rho);
    const vec3 vertex = p.name(x.p + rho);
    const joint_values q = leg_inverse_geometry(p, leg, vertex, static_cast<int>(i));
    const leg_frames f = leg_geometry(p, leg, q);
    const leg_inverse inv = invert_leg_jacobian_in_axis_frame(p, leg, q, ref.det_threshold.at(i), static_cast<int>(i));
    // Vertex velocity v + omega x rho and acceleration, both in B.
    const vec3 wr = p.name(cross(x.w, rho));
    const vec3 v_vertex = p.name(x.v + wr);
    const vec3 a_vertex = p.name(x.vd + cross(x.wd, rho) + cross(x.w, wr));
    joint_values qd, qdd;
    for (int k = 0; k < 3; ++k) qd[k] = p.name(dot(inv.rows[k], v_vertex));
    // Velocity-product part of the vertex acceleration: the leg with zero
    // joint accelerations, at the tip of body 3 (in frame 3: wd x t + w x (w x t)).
    const auto bias = leg_motion(p, leg, f, qd, {0, 0, 0}, zero);
    vec3 bias_3 = bias[2].vd;
    if (leg.has_tip()) {
      const vec3 wt = p.name(cross(bias[2].w, leg.tip));
      bias_3 = p.name(bias_3 + cross(bias[2].wd, leg.tip) + cross(bias[2].w, wt));
    }
    const vec3 bias_B = p.name(mul(f.B_R[2], bias_3));
    const vec3 rhs = p.name(a_vertex - bias_B);
    for (int k = 0; k < 3; ++k) qdd[k] = p.name(dot(inv.rows[k], rhs));
    // Time derivatives along the motion are the solved rates, not those of
    // the inverse geometry's formulas.
    for (int k = 0; k < 3; ++k) {
      if (is_a<symbol>(q[k])) p.set_derivative(q[k], qd[k]);
      if (is_a<symbol>(qd[k])) p.set_derivative(qd[k], qdd[k]);
    }
    s.motion.q.push_back(q);
    s.motion.qd.push_back(qd);
    s.motion.qdd.push_back(qdd);
    s.frames.push_back(f);
    s.inverse.push_back(inv);
  }
  s.jm_inverse = inverse_manipulator_jacobian(p, m, s.inverse, s.rho);
  return s;
}

}  // namespace pkmdyn::gen
