#include "pkmdyn/generator/khalil_ibrahim.hpp"

namespace pkmdyn::gen {

leg_jacobians jacobians_from_joints(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                    const reference_values& ref) {
  leg_jacobians j;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    j.frames.push_back(leg_geometry(p, leg, x.q[i]));
    j.inverse.push_back(
        invert_leg_jacobian(p, leg_jacobian(p, leg, j.frames.back()), ref.det_threshold.at(i), static_cast<int>(i)));
    j.rho.push_back(vertex_offset(p, x.platform, leg));
  }
  j.jm_inverse = inverse_manipulator_jacobian(p, m, j.inverse, j.rho);
  return j;
}

std::array<ex, 6> apply_jm_transpose(program& p, const std::vector<ex>& jm_inverse, const std::array<ex, 6>& y,
                                     const reference_values& ref) {
  const lu_factors lu = lu_factor(p, transpose6(jm_inverse), ref.pivots, true);
  return lu_solve(p, lu, y);
}

std::vector<ex> ki_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const vec3 minus_g = {-m.gravity[0], -m.gravity[1], -m.gravity[2]};
  const wrench wp = platform_wrench(p, m.platform_chi, x.platform, m.gravity, x.wrench);
  vec3 F = wp.f, N = wp.n;
  std::vector<ex> h_active;
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const auto& leg = m.legs[i];
    const auto motion = leg_motion(p, leg, jac.frames[i], x.qd[i], x.qdd[i], minus_g);
    const joint_values h = leg_inverse_dynamics(p, leg, jac.frames[i], motion);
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
  const auto x6 = apply_jm_transpose(p, jac.jm_inverse, {F[0], F[1], F[2], N[0], N[1], N[2]}, ref);
  std::vector<ex> lambda;
  for (std::size_t k = 0; k < 6; ++k) lambda.push_back(p.name(h_active.at(k) + x6[k]));
  return lambda;
}

}  // namespace pkmdyn::gen
