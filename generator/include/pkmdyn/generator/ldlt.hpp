// Straight-line LDL^T factorisation and solve of a symmetric positive
// definite 6 x 6 matrix: no pivoting, so no branch in the generated code, and
// every pivot guarded so a matrix that loses rank stops with a status instead
// of dividing by zero. Used for the Gram matrix of J_M^-1 and for I_M.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pkmdyn/generator/slp.hpp"

namespace pkmdyn::gen {

struct ldlt_factors {
  std::vector<ex> L;          // 36 row-major, strictly lower part used
  std::array<ex, 6> inv_d{};  // 1 / d_k
};

// Guard of every pivot: d_k below threshold[k] (signed: a negative pivot too)
// returns `status`, and so does d_k below `relative` times M_kk (k > 1, M_kk
// the diagonal entry before elimination): in a precision of machine epsilon
// eps, r M_kk with r the root of r = 64 eps (a + b / r) (ir_guard::threshold_in),
// a = relative.rounding, b = relative.amplification. Of an SPD matrix every
// term of d_k = M_kk - sum L_kj^2 d_j is at most M_kk, so d_k's rounding error
// is at most eps M_kk (a + b / rho), rho the least d_j / M_jj before it,
// whatever the size of M; a also takes the error M's own entries carry
// (docs/conventions.md; tests/precision_thresholds_test.cpp measures a and b on MEPaM).
struct ldlt_guard {
  std::array<guard_threshold, 6> threshold{};
  int status = 0;
  std::string what;  // e.g. "parallel singularity: J_M^-1 loses rank"
  guard_threshold relative;  // gram_pivot_relative or inertia_pivot_relative
};

// The Gram matrix of J_M^-1, computed from J_M^-1 in a few products: its own
// LDL^T's rounding dominates (a = 512, b = 8; float r = 1.0e-2, double 3.4e-7).
inline const guard_threshold gram_pivot_relative{0.0, 1.0, 8.0, 512.0};
// I_M, from a long chain through the kinematics: its entries' own error
// dominates (a = 4096, b = 8; float r = 3.3e-2, double 3.4e-7).
inline const guard_threshold inertia_pivot_relative{0.0, 1.0, 8.0, 4096.0};

// M: 36 row-major, lower part (j <= i) read. Without `guard`, no check.
ldlt_factors ldlt_factor(program& p, const std::vector<ex>& M, const ldlt_guard* guard);
// x with M x = w.
std::array<ex, 6> ldlt_solve(program& p, const ldlt_factors& f, const std::array<ex, 6>& w);
// The pivots d_k of a numeric matrix (36 row-major), for the guards' thresholds.
std::array<double, 6> ldlt_pivots(const std::vector<double>& M);

}  // namespace pkmdyn::gen
