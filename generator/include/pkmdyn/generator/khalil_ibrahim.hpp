// Khalil–Ibrahim inverse dynamics (Sect. 4.2, Eq. 40): free legs by recursive
// Newton–Euler, the platform's wrench, and the 6x6 solve with (J_M^-1)^T.
#pragma once

#include "pkmdyn/generator/newton_euler.hpp"

namespace pkmdyn::gen {

// lambda = h_a + J_M^T (w_P + sum_i J_ti^T J_3i^-T(:, passive) h_i,p).
// Reads q, qd, qdd of every joint, R, omega, vdot, omegadot and the wrench
// (not p or v: the legs' own frames carry the positions).
// With `given`, the factorisation of (J_M^-1)^T is an input (the `*_lu`
// scope that sets the solve apart from the dynamics).
std::vector<ex> ki_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref,
                          const lu_factors* given = nullptr);

// The rows of J_3i^-1, J_M^-1 and rho from the joint positions of a motion.
struct leg_jacobians {
  std::vector<leg_frames> frames;
  std::vector<mat3> J;  // J_3i, in B
  std::vector<axis_jacobian> J_axis;  // J_3i in each leg's axis frame
  std::vector<leg_inverse> inverse;
  std::vector<vec3> rho;
  std::vector<ex> jm_inverse;
};
leg_jacobians jacobians_from_joints(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                    const reference_values& ref);

// x = J_M^T y: by the structured solve (jm_transpose.hpp) where the legs'
// passive axes keep their directions, else through the LDL^T factors of the
// Gram matrix of J_M^-1.
std::array<ex, 6> apply_jm_transpose(program& p, const sym_mechanism& m, const leg_jacobians& jac,
                                     const std::array<ex, 6>& y, const reference_values& ref);

// J_M (6 x 6, row-major), by the same solve: row k is J_M^T e_k.
std::vector<ex> manipulator_jacobian(program& p, const sym_mechanism& m, const leg_jacobians& jac,
                                     const reference_values& ref);

// The factorisation as an input array "jm_lu" (36 LU entries, then the 6
// inverse pivots), as `jm_lu` computes it.
lu_factors declare_lu_input(program& p, const reference_values& ref);
std::vector<ex> lu_output(const lu_factors& f);

}  // namespace pkmdyn::gen
