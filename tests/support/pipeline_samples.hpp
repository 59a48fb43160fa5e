// Samples of trajectory A as the pipeline functions' arguments, flattened in
// the order of pkmdyn/batch.hpp's columns (R 9, p v omega vdot omegadot 3 each,
// wrench 6 -> q 9, lambda 6, tau 6), for the batch tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::test {

constexpr int pipeline_in_columns = 30;
constexpr int pipeline_out_columns = 21;

struct pipeline_sample {
  double x[pipeline_in_columns];
};

// n samples of trajectory A, with a nonzero wrench so that its columns reach
// the outputs too.
inline std::vector<pipeline_sample> trajectory_a_samples(int n) {
  trajectory_description tr = paper_trajectory('A');
  tr.samples = n;
  std::vector<pipeline_sample> out(n);
  for (int i = 0; i < n; ++i) {
    const platform_state s = evaluate(tr, tr.time(i));
    double* x = out[i].x;
    std::copy(s.R.begin(), s.R.end(), x);
    std::copy(s.p.begin(), s.p.end(), x + 9);
    std::copy(s.v.begin(), s.v.end(), x + 12);
    std::copy(s.omega.begin(), s.omega.end(), x + 15);
    std::copy(s.vdot.begin(), s.vdot.end(), x + 18);
    std::copy(s.omegadot.begin(), s.omegadot.end(), x + 21);
    for (int k = 0; k < 6; ++k) x[24 + k] = (k + 1) * 0.5 * std::cos(0.01 * i + k);
  }
  return out;
}

}  // namespace pkmdyn::test
