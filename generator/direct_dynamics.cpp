#include "pkmdyn/generator/direct_dynamics.hpp"

#include <stdexcept>

#include "pkmdyn/generator/noc.hpp"

namespace pkmdyn::gen {

std::vector<ex> ki_inertia(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref) {
  const leg_jacobians jac = jacobians_from_joints(p, m, x, ref);
  const std::vector<ex> JM = manipulator_jacobian(p, m, jac, ref);
  // At rest and without gravity the KI model is I_M qdd_A alone.
  sym_mechanism still = m;
  still.gravity = {0, 0, 0};
  const vec3 zero = {0, 0, 0};
  std::vector<ex> I(36);
  for (int c = 0; c < 6; ++c) {
    const std::array<ex, 6> a = {JM[c], JM[6 + c], JM[12 + c], JM[18 + c], JM[24 + c], JM[30 + c]};
    mechanism_motion u;
    u.q = x.q;
    u.platform = x.platform;
    u.platform.v = zero;
    u.platform.w = zero;
    u.platform.vd = {a[0], a[1], a[2]};
    u.platform.wd = {a[3], a[4], a[5]};
    u.wrench = {0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < m.legs.size(); ++i) {
      // Joint accelerations J_3i^-1 J_ti tdot_P: no velocity products at rest.
      joint_values qdd;
      for (int k = 0; k < 3; ++k) {
        const auto row = platform_row(p, jac.inverse[i].rows[k], jac.rho[i]);
        ex s = 0;
        for (int r = 0; r < 6; ++r) s += row[r] * a[r];
        qdd[k] = p.name(s);
      }
      u.qd.push_back({0, 0, 0});
      u.qdd.push_back(qdd);
    }
    const std::vector<ex> col = ki_lambda(p, still, u, ref);
    for (int r = 0; r < 6; ++r) I[6 * r + c] = col[r];
  }
  // Symmetric by construction; the upper triangle is the one rounding leaves exact.
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < r; ++c) I[6 * r + c] = I[6 * c + r];
  return I;
}

direct_dynamics_result direct_dynamics(program& p, const sym_mechanism& m, const solved_kinematics& k,
                                       const std::array<ex, 6>& lambda, const std::string& method,
                                       const reference_values& ref) {
  if (method != "ki" && method != "noc") throw std::invalid_argument("direct_dynamics: unknown method " + method);
  const bool ki = method == "ki";
  const std::vector<ex> lambda0 = ki ? ki_lambda(p, m, k.motion, ref) : noc_lambda(p, m, k.motion, ref);
  const std::vector<ex> I = ki ? ki_inertia(p, m, k.motion, ref) : noc_inertia(p, m, k.motion, ref);
  std::array<ex, 6> rhs;
  for (int r = 0; r < 6; ++r) rhs[r] = p.name(lambda[r] - lambda0.at(r));
  const ldlt_guard g{ref.inertia_threshold, status_inertia_singular,
                     "the generalised inertia matrix I_M is not positive definite", inertia_pivot_relative};
  const std::array<ex, 6> y = ldlt_solve(p, ldlt_factor(p, I, &g), rhs);
  std::vector<ex> a0;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    for (int j = 0; j < 3; ++j)
      if (m.legs[i].joints[j].active) a0.push_back(k.motion.qdd[i][j]);
  if (a0.size() != 6) throw std::logic_error("direct_dynamics: needs six active joints");
  direct_dynamics_result r;
  for (int j = 0; j < 6; ++j) r.qdd_active[j] = p.name(a0[j] + y[j]);
  const std::vector<ex> JM = manipulator_jacobian(p, m, jacobians_from_joints(p, m, k.motion, ref), ref);
  for (int i = 0; i < 6; ++i) {
    ex e = 0;
    for (int j = 0; j < 6; ++j) e += JM[6 * i + j] * y[j];
    r.platform_acceleration[i] = p.name(e);
  }
  return r;
}

}  // namespace pkmdyn::gen
