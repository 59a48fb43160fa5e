// Structural tests on the numeric KK table, as the loader snaps it (angles
// within 1e-12 rad of a multiple of pi/2 are that multiple, lengths within
// 1e-15 m of zero are zero), and what every leg type reports about a pose.
#pragma once

#include <array>
#include <cmath>

#include "pkmdyn/description.hpp"

namespace pkmdyn::legs {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double angle_snap = 1e-12;
inline constexpr double length_zero = 1e-15;

inline bool is_zero(double length) { return std::abs(length) < length_zero; }
inline bool is_zero(const std::array<double, 3>& v) { return is_zero(v[0]) && is_zero(v[1]) && is_zero(v[2]); }
inline bool is_zero(const angle& a) { return std::abs(std::remainder(a.value, 2 * pi)) < angle_snap; }
inline bool is_multiple_of_pi(const angle& a) { return std::abs(std::remainder(a.value, pi)) < angle_snap; }
inline bool is_quarter_turn(const angle& a) {
  return std::abs(std::remainder(a.value - pi / 2, pi)) < angle_snap;
}

// How far a leg's pose is from its type's limits, both 0 at the limit and
// positive inside: `reach` (how far the vertex is from the edge of the leg's
// reach), `branch` (how far from where two assembly branches meet).
struct leg_margins {
  double reach;
  double branch;
};

}  // namespace pkmdyn::legs
