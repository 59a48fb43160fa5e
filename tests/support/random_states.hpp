// Seeded random reachable states of a mechanism, for the tests that compare
// models state by state.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <random>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::test {

inline constexpr double pi = 3.14159265358979323846;

// Seeded random reachable states: pose coordinates within `spread.pose`
// about home (by default the paper's amplitudes), rates and accelerations
// within amplitude * w and amplitude * w^2 (by default w = 6 pi / 10 s, the
// fastest harmonic of A and B), leg
// states from the runtime kinematics. States close to a leg or parallel
// singularity (|sin beta_b| < 0.1 or cond(J_M^-1) > 1e3) are drawn again: near
// there the models agree only to the conditioning, which is not what is tested.
struct state_spread {
  std::array<double, 6> pose = {0.05, 0.04, 0.07, pi / 4, pi / 6, pi / 5};  // m, m, m, rad, rad, rad
  double w = 6 * pi / 10;                                                   // rad/s
};

struct random_set {
  std::vector<mechanism_state> states;
  int rejected = 0;
};

inline random_set random_states(const mechanism_description& m, int count, unsigned seed, bool wrench,
                                const state_spread& spread = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::array<double, 6> home = m.home ? *m.home : std::array<double, 6>{0, 0, 0.26, 0, 0, 0};
  const std::array<double, 6>& amp = spread.pose;
  const double w = spread.w;
  random_set r;
  while (static_cast<int>(r.states.size()) < count) {
    REQUIRE(r.rejected < 20 * count);
    pose_coordinates c;
    for (int k = 0; k < 6; ++k) {
      c.x[k] = home[k] + amp[k] * u(rng);
      c.xd[k] = amp[k] * w * u(rng);
      c.xdd[k] = amp[k] * w * w * u(rng);
    }
    std::array<double, 6> wr{};
    for (int k = 0; k < 6; ++k) wr[k] = (k < 3 ? 2.0 : 0.1) * u(rng);
    const platform_state ps = platform_state_from_coordinates(c);
    try {
      const runtime::kinematic_margins mg = runtime::margins(m, ps);
      if (mg.branch_margin < 0.1 || mg.jm_condition > 1e3) {
        ++r.rejected;
        continue;
      }
      mechanism_state s = runtime::solve_kinematics(m, ps);
      if (wrench) s.wrench = wr;
      r.states.push_back(s);
    } catch (const kinematics_error&) {
      ++r.rejected;
    }
  }
  return r;
}

}  // namespace pkmdyn::test
