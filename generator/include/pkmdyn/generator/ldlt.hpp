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
// returns `status`.
struct ldlt_guard {
  std::array<guard_threshold, 6> threshold{};
  int status = 0;
  std::string what;  // e.g. "parallel singularity: J_M^-1 loses rank"
};

// M: 36 row-major, lower part (j <= i) read. Without `guard`, no check.
ldlt_factors ldlt_factor(program& p, const std::vector<ex>& M, const ldlt_guard* guard);
// x with M x = w.
std::array<ex, 6> ldlt_solve(program& p, const ldlt_factors& f, const std::array<ex, 6>& w);
// The pivots d_k of a numeric matrix (36 row-major), for the guards' thresholds.
std::array<double, 6> ldlt_pivots(const std::vector<double>& M);

}  // namespace pkmdyn::gen
