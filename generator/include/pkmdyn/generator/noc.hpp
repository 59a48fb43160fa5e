// Natural Orthogonal Complement (Sect. 4.1): twist maps S_b of every body in
// the active joint rates, and the model in two forms: the projection
// lambda = sum_b S_b^T w_b and the paper's dense I_M, C_M, lambda_g products.
#pragma once

#include "pkmdyn/generator/khalil_ibrahim.hpp"

namespace pkmdyn::gen {

// lambda = sum_b S_b^T w_b with t_b, tdot_b from the body Jacobians and their
// time derivatives: J_M^T (w_P + sum_i J_ti^T J_3i^-T sum_b J_b^T w_b).
std::vector<ex> noc_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref);

// The explicit twist maps (60 x 6 as ten 6 x 6 blocks, body frames) and the
// dense model: lambda = I_M qddot_A + C_M qdot_A - lambda_g - J_M^T w_ext.
std::vector<ex> noc_dense_lambda(program& p, const sym_mechanism& m, const mechanism_motion& x,
                                 const reference_values& ref);

// I_M = S^T M S (6 x 6, row-major), from the joint positions and the platform pose.
std::vector<ex> noc_inertia(program& p, const sym_mechanism& m, const mechanism_motion& x, const reference_values& ref);

}  // namespace pkmdyn::gen
