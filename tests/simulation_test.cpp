// Forward simulation (runtime/src/simulation.cpp) with the compiled direct
// model: the feed-forward torques of trajectory A reproduce it open loop,
// computed torque pulls an offset start onto trajectory B, and a simulation
// without torques visibly fails, so the first two can.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/simulation.hpp"
#include "mepam_fixed.hpp"

using namespace pkmdyn;
namespace fx = pkmdyn::mepam::fixed;
using runtime::vector6;

namespace {

const mechanism_description& mepam_config() {
  static const mechanism_description m = gen::load_mechanism("configs/mepam.yaml");
  return m;
}

std::array<double, 9> flat(const Eigen::Matrix3d& R) {
  std::array<double, 9> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = R(i, j);
  return r;
}

// Compiled models: ddm_noc_full and pipeline_ki_full (fixed mode, no wrench).
const runtime::direct_model direct = [](const runtime::resolved_state& s, const vector6& lambda) {
  const auto R = flat(s.pose.R);
  const std::array<double, 6> wrench{};
  vector6 qdd, tdot;
  REQUIRE(fx::ddm_noc_full(R.data(), s.pose.p.data(), s.twist.data(), s.twist.data() + 3, lambda.data(),
                           wrench.data(), qdd.data(), tdot.data()) == 0);
  return qdd;
};

const runtime::inverse_model inverse = [](const runtime::resolved_state& s, const vector6& tdot) {
  const auto R = flat(s.pose.R);
  const std::array<double, 6> wrench{};
  std::array<double, 9> q{};
  vector6 lambda, tau;
  REQUIRE(fx::pipeline_ki_full(R.data(), s.pose.p.data(), s.twist.data(), s.twist.data() + 3, tdot.data(),
                               tdot.data() + 3, wrench.data(), q.data(), lambda.data(), tau.data()) == 0);
  return lambda;
};

struct drift {
  double position = 0, orientation = 0;
};

drift max_drift(const trajectory_description& tr, const std::vector<runtime::simulation_sample>& run) {
  drift d;
  for (const auto& s : run) {
    const vector6 e = runtime::pose_error(tr, s.t, s.s);
    d.position = std::max(d.position, e.head<3>().norm());
    d.orientation = std::max(d.orientation, e.tail<3>().norm());
  }
  return d;
}

std::vector<runtime::simulation_sample> open_loop(const trajectory_description& tr, double dt, double duration,
                                                  const runtime::force_law& u) {
  const auto x0 = runtime::state_of(mepam_config(), evaluate(tr, 0.0));
  return runtime::simulate(mepam_config(), 0.0, x0.x, x0.s.pose, dt, static_cast<int>(std::lround(duration / dt)), direct, u);
}

}  // namespace

TEST_CASE("pose_coordinates_of inverts platform_state_from_coordinates", "[simulation]") {
  const auto tr = paper_trajectory('B');
  for (int k = 0; k < 50; ++k) {
    const pose_coordinates c = evaluate_coordinates(tr, 0.2 * k);
    const platform_state s = platform_state_from_coordinates(c);
    const auto x = runtime::pose_coordinates_of(runtime::rotation_matrix(s.R), runtime::to_vector(s.p));
    for (int i = 0; i < 6; ++i) CHECK(x[i] == Approx(c.x[i]).margin(1e-14));
  }
}

TEST_CASE("open loop: the feed-forward torques of trajectory A reproduce it for 1 s", "[simulation]") {
  const auto tr = paper_trajectory('A');
  const runtime::force_law ff = runtime::feed_forward(mepam_config(), tr, inverse);
  const auto run = open_loop(tr, 1e-3, 1.0, ff);
  REQUIRE(run.size() == 1001u);
  CHECK(run.back().t == Approx(1.0));
  const drift d = max_drift(tr, run);
  const drift coarse = max_drift(tr, open_loop(tr, 4e-3, 1.0, ff));
  int iterations = 0;
  for (const auto& s : run) iterations = std::max(iterations, s.s.pose.iterations);
  std::printf("[simulation] open loop A, 1 s: drift %.3e m, %.3e rad at dt = 1e-3; %.3e m, %.3e rad at dt = 4e-3; "
              "at most %d Newton iterations per pose\n",
              d.position, d.orientation, coarse.position, coarse.orientation, iterations);
  CHECK(d.position < 1e-6);
  CHECK(d.orientation < 1e-6);
  // What limits it is the integrator's O(dt^4) truncation (measured: 1.9e-10 m
  // and 1.1e-8 rad at 1e-3, about 250 times more at 4e-3), not the model.
  CHECK(coarse.orientation > 50 * d.orientation);
}

TEST_CASE("without torques the platform falls: the drift check can fail", "[simulation]") {
  const auto tr = paper_trajectory('A');
  const runtime::force_law none = [](double, const runtime::resolved_state&) { return vector6::Zero().eval(); };
  const drift d = max_drift(tr, open_loop(tr, 1e-3, 0.1, none));
  std::printf("[simulation] no torques, 0.1 s: drift %.3e m, %.3e rad\n", d.position, d.orientation);
  CHECK(d.position > 1e-3);
}

TEST_CASE("computed torque pulls an offset start onto trajectory B", "[simulation]") {
  const auto tr = paper_trajectory('B');
  pose_coordinates c0 = evaluate_coordinates(tr, 0.0);
  const std::array<double, 6> offset = {0.005, -0.004, 0.003, 0.03, -0.02, 0.02};
  for (int k = 0; k < 6; ++k) c0.x[k] += offset[k];
  const auto x0 = runtime::state_of(mepam_config(), platform_state_from_coordinates(c0));
  const double kp = 100, kd = 20;  // critically damped, time constant 0.1 s
  const auto run = runtime::simulate(mepam_config(), 0.0, x0.x, x0.s.pose, 1e-3, 3000, direct,
                                     runtime::computed_torque(tr, inverse, kp, kd));
  // Worst error in each 0.5 s window.
  std::vector<double> window(6, 0.0);
  for (const auto& s : run) {
    const vector6 e = runtime::pose_error(tr, s.t, s.s);
    const double size = std::max(e.head<3>().norm() / mepam_config().length_scale(), e.tail<3>().norm());
    window[std::min<std::size_t>(5, static_cast<std::size_t>(s.t / 0.5))] =
        std::max(window[std::min<std::size_t>(5, static_cast<std::size_t>(s.t / 0.5))], size);
  }
  std::printf("[simulation] computed torque on B from an offset: worst error per 0.5 s window (m / L, rad):");
  for (double w : window) std::printf(" %.2e", w);
  std::printf("\n");
  for (std::size_t k = 1; k < window.size(); ++k) CHECK(window[k] < window[k - 1]);
  // e(t) ~ (1 + t/tau) exp(-t/tau): at 2.5 s about 3e-10 of the start.
  CHECK(window.back() < 1e-6 * window.front());
}
