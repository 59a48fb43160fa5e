// The full state of a mechanism: what every inverse dynamic model reads.
#pragma once

#include <array>
#include <vector>

#include "pkmdyn/trajectory.hpp"

namespace pkmdyn {

// Joint positions, rates and accelerations of one leg, in KK order (rad or m).
struct leg_joint_state {
  std::array<double, 3> q{}, qd{}, qdd{};
};

struct mechanism_state {
  platform_state platform;              // pose, twist, acceleration of P, in B
  std::vector<leg_joint_state> legs;    // one per leg
  std::array<double, 6> wrench{};       // external wrench on the platform, in B:
                                        // force (N), then moment about P's origin (N m)
};

}  // namespace pkmdyn
