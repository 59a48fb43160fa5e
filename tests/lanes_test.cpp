// pkmdyn::simd::lanes and evaluate_batch (runtime/include/pkmdyn/{lanes,batch}.hpp):
// the generated pipeline instantiated on lanes<double, 4> against the library's
// double instantiation, along trajectory A, and per-sample statuses of a batch
// that holds an unreachable sample.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "mepam_fixed.hpp"
#include "pkmdyn/batch.hpp"
#include "pkmdyn/lanes.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/pipeline_samples.hpp"

namespace {

namespace fx = pkmdyn::mepam::fixed;
using lanes4 = pkmdyn::simd::lanes<double, 4>;

constexpr int in_columns = pkmdyn::test::pipeline_in_columns;
constexpr int out_columns = pkmdyn::test::pipeline_out_columns;
using sample = pkmdyn::test::pipeline_sample;
std::vector<sample> trajectory_a(int n) { return pkmdyn::test::trajectory_a_samples(n); }

struct scalar_result {
  int status = 0;
  double y[out_columns];
};

scalar_result scalar(const sample& s) {
  scalar_result r;
  const double* x = s.x;
  r.status = fx::pipeline_ki_base<double>(x, x + 9, x + 12, x + 15, x + 18, x + 21, x + 24, r.y, r.y + 9, r.y + 15);
  return r;
}

// |a - b| over the largest |b| of the same output argument (q, lambda, tau).
double relative_error(const double* a, const double* b) {
  double worst = 0.0;
  const int begin[] = {0, 9, 15}, end[] = {9, 15, 21};
  for (int g = 0; g < 3; ++g) {
    double scale = 0.0;
    for (int c = begin[g]; c < end[g]; ++c) scale = std::max(scale, std::abs(b[c]));
    for (int c = begin[g]; c < end[g]; ++c) worst = std::max(worst, std::abs(a[c] - b[c]) / scale);
  }
  return worst;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Structure-of-arrays copy of samples, with output columns preset to a sentinel.
struct soa {
  std::vector<double> in, out;
  std::vector<const double*> in_cols;
  std::vector<double*> out_cols;
  std::vector<int> status;

  soa(const std::vector<sample>& s, double sentinel)
      : in(in_columns * s.size()), out(out_columns * s.size(), sentinel), status(s.size(), 12345) {
    const std::size_t n = s.size();
    for (int c = 0; c < in_columns; ++c) {
      for (std::size_t i = 0; i < n; ++i) in[c * n + i] = s[i].x[c];
      in_cols.push_back(in.data() + c * n);
    }
    for (int c = 0; c < out_columns; ++c) out_cols.push_back(out.data() + c * n);
  }
  double y(int c, std::size_t i) const { return out_cols[c][i]; }
};

// Sample i of the batch against the scalar function on the same inputs.
double error_against_scalar(const soa& b, const sample& s, std::size_t i) {
  const scalar_result ref = scalar(s);
  double got[out_columns];
  for (int c = 0; c < out_columns; ++c) got[c] = b.y(c, i);
  return relative_error(got, ref.y);
}

const auto pipeline = [](auto... a) { return fx::pipeline_ki_base(a...); };

}  // namespace

TEST_CASE("lanes: arithmetic is per lane and a guard fails when any lane fails", "[lanes]") {
  lanes4 a;
  for (int k = 0; k < 4; ++k) a[k] = k + 1.0;  // 1 2 3 4
  const lanes4 b = -(a * 2.0 - 1.0) / a + 0.5;
  for (int k = 0; k < 4; ++k) CHECK(b[k] == -((k + 1.0) * 2.0 - 1.0) / (k + 1.0) + 0.5);
  const lanes4 s = atan2(sin(a), cos(a));
  for (int k = 0; k < 4; ++k) CHECK(s[k] == std::atan2(std::sin(k + 1.0), std::cos(k + 1.0)));

  CHECK_FALSE(!(a <= lanes4(4.0)));
  CHECK(!(a <= lanes4(3.5)));      // lane 3 fails
  CHECK(!(abs(-a) >= lanes4(2.0)));  // lane 0 fails
  CHECK((a >= lanes4(1.0)).all());
  lanes4 with_nan = a;
  with_nan[2] = std::nan("");
  CHECK(!(abs(with_nan) <= lanes4(10.0)));  // NaN fails a guard, as in the scalar code
}

TEST_CASE("lanes: pipeline_ki_base on lanes<double, 4> equals the double instantiation", "[lanes]") {
  const std::vector<sample> samples = trajectory_a(1024);
  double worst = 0.0;
  int identical = 0, values = 0;
  for (std::size_t i = 0; i < samples.size(); i += 4) {
    lanes4 x[in_columns];
    for (int c = 0; c < in_columns; ++c)
      for (int k = 0; k < 4; ++k) x[c][k] = samples[i + k].x[c];
    lanes4 y[out_columns];
    const int status = fx::pipeline_ki_base(x, x + 9, x + 12, x + 15, x + 18, x + 21, x + 24, y, y + 9, y + 15);
    REQUIRE(status == 0);
    for (int k = 0; k < 4; ++k) {
      const scalar_result ref = scalar(samples[i + k]);
      REQUIRE(ref.status == 0);
      double got[out_columns];
      for (int c = 0; c < out_columns; ++c) {
        got[c] = y[c][k];
        identical += same_bits(got[c], ref.y[c]);
        ++values;
      }
      worst = std::max(worst, relative_error(got, ref.y));
    }
  }
  INFO("bit-identical values: " << identical << " of " << values);
  CHECK(worst <= 1e-14);
}

TEST_CASE("lanes: evaluate_batch over 1024 samples of trajectory A", "[lanes]") {
  const std::vector<sample> samples = trajectory_a(1024);
  soa b(samples, -1.0);
  const std::size_t failed = pkmdyn::simd::evaluate_batch(pipeline, pkmdyn::simd::pipeline_signature{},
                                                          samples.size(), b.in_cols.data(), b.out_cols.data(),
                                                          b.status.data());
  CHECK(failed == 0);
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    REQUIRE(b.status[i] == 0);
    worst = std::max(worst, error_against_scalar(b, samples[i], i));
  }
  CHECK(worst <= 1e-14);
}

TEST_CASE("lanes: an unreachable sample gets its status, the others their outputs", "[lanes]") {
  // n = 1023: blocks of 4 and a scalar tail of 3; one bad sample in a block,
  // one in the tail.
  std::vector<sample> samples = trajectory_a(1023);
  const std::size_t bad[] = {517, 1021};
  for (std::size_t i : bad) {
    samples[i].x[9] = 0.0;
    samples[i].x[10] = 0.0;
    samples[i].x[11] = 5.0;  // p = (0, 0, 5): far out of reach
    REQUIRE(scalar(samples[i]).status == fx::status_unreachable);
  }
  const double sentinel = 7.25;
  soa b(samples, sentinel);
  const std::size_t failed = pkmdyn::simd::evaluate_batch(pipeline, pkmdyn::simd::pipeline_signature{},
                                                          samples.size(), b.in_cols.data(), b.out_cols.data(),
                                                          b.status.data());
  CHECK(failed == 2);
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const bool is_bad = i == bad[0] || i == bad[1];
    INFO("sample " << i);
    if (is_bad) {
      CHECK(b.status[i] == fx::status_unreachable);
      for (int c = 0; c < out_columns; ++c) CHECK(b.y(c, i) == sentinel);  // outputs untouched
      continue;
    }
    REQUIRE(b.status[i] == 0);
    worst = std::max(worst, error_against_scalar(b, samples[i], i));
  }
  CHECK(worst <= 1e-14);
}

TEST_CASE("lanes: a NaN or infinite input of one sample gives it status_non_finite, the others their outputs",
          "[lanes]") {
  // One poisoned element in a block of 4 (the block fails, each sample is then
  // run alone) and one in the scalar tail, in three different input columns.
  std::vector<sample> samples = trajectory_a(1023);
  const std::size_t bad[] = {5, 518, 1022};
  const int column[] = {0, 16, 29};  // R[0], omega[1], wrench[5]
  const double value[] = {std::nan(""), HUGE_VAL, -HUGE_VAL};
  for (int k = 0; k < 3; ++k) samples[bad[k]].x[column[k]] = value[k];
  const double sentinel = 7.25;
  soa b(samples, sentinel);
  const std::size_t failed = pkmdyn::simd::evaluate_batch(pipeline, pkmdyn::simd::pipeline_signature{},
                                                          samples.size(), b.in_cols.data(), b.out_cols.data(),
                                                          b.status.data());
  CHECK(failed == 3);
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    INFO("sample " << i);
    if (i == bad[0] || i == bad[1] || i == bad[2]) {
      CHECK(b.status[i] == fx::status_non_finite);
      for (int c = 0; c < out_columns; ++c) CHECK(b.y(c, i) == sentinel);  // outputs untouched
      continue;
    }
    REQUIRE(b.status[i] == 0);
    worst = std::max(worst, error_against_scalar(b, samples[i], i));
  }
  CHECK(worst <= 1e-14);
}
