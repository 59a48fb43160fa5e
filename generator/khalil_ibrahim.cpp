#include "pkmdyn/generator/khalil_ibrahim.hpp"

#include "pkmdyn/generator/jm_transpose.hpp"

namespace pkmdyn::gen {

leg_jacobians jacobians_from_joints(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                    const reference_values& ref) {
  leg_jacobians j;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    j.frames.push_back(leg_geometry(p, leg, x.q[i]));
    j.J.push_back(leg_jacobian(p, leg, j.frames.back()));
    j.J_axis.push_back(leg_jacobian_in_axis_frame(p, leg, x.q[i]));
    j.inverse.push_back(invert_leg_jacobian_in_axis_frame(p, leg, x.q[i], ref.det_threshold.at(i), static_cast<int>(i)));
    j.rho.push_back(vertex_offset(p, x.platform, leg));
  }
  j.jm_inverse = inverse_manipulator_jacobian(p, m, j.inverse, j.rho);
  return j;
}

std::array<ex, 6> apply_jm_transpose(program& p, const sym_mechanism& m, const leg_jacobians& jac,
                                     const std::array<ex, 6>& y, const reference_values& ref) {
  if (const auto s = structured_jm_transpose::build(p, m, jac.J_axis, jac.rho, ref.wrench_det_threshold))
    return s->apply(p, y);
  return lu_solve(p, lu_factor(p, jac.jm_inverse, ref.pivots, true), y);
}

std::vector<ex> manipulator_jacobian(program& p, const sym_mechanism& m, const leg_jacobians& jac,
                                     const reference_values& ref) {
  std::vector<ex> JM(36);
  if (const auto s = structured_jm_transpose::build(p, m, jac.J_axis, jac.rho, ref.wrench_det_threshold)) {
    for (int k = 0; k < 6; ++k) {
      std::array<ex, 6> e{0, 0, 0, 0, 0, 0};
      e[k] = 1;
      const auto row = s->apply(p, e);
      for (int c = 0; c < 6; ++c) JM[6 * k + c] = row[c];
    }
    return JM;
  }
  const lu_factors f = lu_factor(p, jac.jm_inverse, ref.pivots, true);
  for (int c = 0; c < 6; ++c) {
    std::array<ex, 6> e{0, 0, 0, 0, 0, 0};
    e[c] = 1;
    const auto x = lu_solve_direct(p, f, e);
    for (int r = 0; r < 6; ++r) JM[6 * r + c] = x[r];
  }
  return JM;
}

lu_factors declare_lu_input(program& p, const reference_values& ref) {
  const auto in = p.input("jm_lu", 78,
                          "J_M^-1 (36, row-major), the LDL^T factor L of J_M^-1 J_M^-T (36, row-major, strictly lower "
                          "part), then the 6 inverse pivots 1/d_k, as jm_lu returns them");
  lu_factors f;
  f.B.assign(in.begin(), in.begin() + 36);
  f.gram.L.assign(in.begin() + 36, in.begin() + 72);
  for (int k = 0; k < 6; ++k) f.gram.inv_d[k] = in[72 + k];
  f.s2 = pow(number(ref.pivots.length_scale), -2);
  for (const auto& e : in) p.set_constant(e);
  return f;
}

std::vector<ex> lu_output(const lu_factors& f) {
  std::vector<ex> r(f.B.begin(), f.B.end());
  r.insert(r.end(), f.gram.L.begin(), f.gram.L.end());
  r.insert(r.end(), f.gram.inv_d.begin(), f.gram.inv_d.end());
  return r;
}

std::vector<ex> ki_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref,
                          const lu_factors* given) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const vec3 minus_g = {-m.gravity[0], -m.gravity[1], -m.gravity[2]};
  const wrench wp = platform_wrench(p, m.platform_chi, x.platform, m.gravity, x.wrench);
  vec3 F = wp.f, N = wp.n;
  std::vector<ex> h_active;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    const auto motion = leg_motion(p, leg, jac.frames[i], x.qd[i], x.qdd[i], minus_g);
    const joint_values h = leg_inverse_dynamics(p, leg, jac.frames[i], motion, x.qd[i], x.qdd[i]);
    vec3 f_leg = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      if (leg.joints[k].active) {
        h_active.push_back(h[k]);
      } else if (!h[k].is_zero()) {
        // The passive joint's force, carried to the vertex by J_3i^-T(:, k).
        f_leg = f_leg + h[k] * jac.inverse[i].rows[k];
      }
    }
    f_leg = p.name(f_leg);
    F = p.name(F + f_leg);
    N = p.name(N + cross(jac.rho[i], f_leg));
  }
  const std::array<ex, 6> y = {F[0], F[1], F[2], N[0], N[1], N[2]};
  const auto x6 = given ? lu_solve(p, *given, y) : apply_jm_transpose(p, m, jac, y, ref);
  std::vector<ex> lambda;
  for (std::size_t k = 0; k < 6; ++k) lambda.push_back(p.name(h_active.at(k) + x6[k]));
  return lambda;
}

}  // namespace pkmdyn::gen
