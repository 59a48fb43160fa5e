// Direct dynamic model (simulation): the active joint accelerations that
// given active joint forces produce, qddot_A = I_M^-1 (lambda - C_M qdot_A +
// lambda_g + J_M^T w_ext), from the same derivations as the inverse models.
#pragma once

#include "pkmdyn/generator/khalil_ibrahim.hpp"

namespace pkmdyn::gen {

// I_M (6 x 6, row-major) by Khalil-Ibrahim with unit accelerations: column j
// is the KI model at rest, without gravity, for qddot_A = e_j (the platform
// accelerating along column j of J_M). Reads q, R and p of `x`.
std::vector<ex> ki_inertia(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref);

struct direct_dynamics_result {
  std::array<ex, 6> qdd_active;  // active joint accelerations, legs in order, KK order
  std::array<ex, 6> platform_acceleration;  // [vdot; omegadot], in B
};

// `k`: the kinematics of the current pose and twist with the platform's
// acceleration zero (so that k.motion.qdd holds the velocity-product part
// a0 of the active accelerations). lambda = I_M qdd_A + h, and the model at
// zero platform acceleration gives lambda0 = I_M a0 + h, hence
// qdd_A = a0 + I_M^-1 (lambda - lambda0) and tdot_P = J_M (qdd_A - a0).
// `method` "ki" or "noc" chooses the derivation of both lambda0 and I_M.
direct_dynamics_result direct_dynamics(program& p, const sym_mechanism& m, const solved_kinematics& k,
                                       const std::array<ex, 6>& lambda, const std::string& method,
                                       const reference_values& ref);

}  // namespace pkmdyn::gen
