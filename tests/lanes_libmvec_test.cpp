// lanes<double, 4, libmvec_avx2> (runtime/include/pkmdyn/lanes_libmvec.hpp):
// the generated pipeline's batch with glibc's vector math against the
// library's scalar double instantiation, along trajectory A. Built with AVX2
// flags, and only where the configuring machine runs them (tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mepam_fixed.hpp"
#include "pkmdyn/batch.hpp"
#include "pkmdyn/lanes_libmvec.hpp"
#include "support/pipeline_samples.hpp"

namespace {

constexpr int in_columns = pkmdyn::test::pipeline_in_columns;
constexpr int out_columns = pkmdyn::test::pipeline_out_columns;

}  // namespace

TEST_CASE("lanes_libmvec: the batch on libmvec stays within 1e-12 of the scalar pipeline along A", "[lanes]") {
  const auto samples = pkmdyn::test::trajectory_a_samples(201);  // 50 blocks of four and one alone
  const int n = static_cast<int>(samples.size());
  std::vector<double> in(in_columns * n), out(out_columns * n, 0.0), ref(out_columns * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double* x = samples[i].x;
    for (int c = 0; c < in_columns; ++c) in[c * n + i] = x[c];
    double y[out_columns];
    REQUIRE(pkmdyn::mepam::fixed::pipeline_ki_base(x, x + 9, x + 12, x + 15, x + 18, x + 21, x + 24, y, y + 9,
                                                   y + 15) == 0);
    for (int c = 0; c < out_columns; ++c) ref[c * n + i] = y[c];
  }
  std::vector<const double*> in_cols;
  std::vector<double*> out_cols;
  for (int c = 0; c < in_columns; ++c) in_cols.push_back(in.data() + c * n);
  for (int c = 0; c < out_columns; ++c) out_cols.push_back(out.data() + c * n);
  std::vector<int> status(n, -99);
  const auto f = [](auto... a) { return pkmdyn::mepam::fixed::pipeline_ki_base(a...); };
  const std::size_t failed = pkmdyn::simd::evaluate_batch<double, 4, pkmdyn::simd::libmvec_avx2>(
      f, pkmdyn::simd::pipeline_signature{}, n, in_cols.data(), out_cols.data(), status.data());
  CHECK(failed == 0);
  CHECK(std::all_of(status.begin(), status.end(), [](int s) { return s == 0; }));
  // Error per output column relative to the column's largest magnitude.
  double worst = 0;
  for (int c = 0; c < out_columns; ++c) {
    double scale = 0, err = 0;
    for (int i = 0; i < n; ++i) {
      scale = std::max(scale, std::fabs(ref[c * n + i]));
      err = std::max(err, std::fabs(out[c * n + i] - ref[c * n + i]));
    }
    worst = std::max(worst, err / scale);
  }
  std::printf("lanes_libmvec: worst relative difference from the scalar pipeline along A: %.2e\n", worst);
  CHECK(worst > 0);  // libmvec is not bit for bit: a zero would mean the scalar path ran
  CHECK(worst < 1e-12);
}
