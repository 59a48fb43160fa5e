// The reference pose the singularity thresholds are taken at when a config has
// no `home` (docs/conventions.md, "Generated functions"): found numerically with the
// runtime's criteria (runtime/include/pkmdyn/kinematics.hpp), so that the
// guards of statuses -2, -3 and -5 are on for every config.
#pragma once

#include <array>
#include <string>

#include "pkmdyn/description.hpp"

namespace pkmdyn::gen {

struct reference_pose {
  std::array<double, 6> pose{};  // [px py pz phi1 phi2 phi3] (m, rad), B_R_P = I: phi = 0
  double score = 0.0;            // min over legs of sigma_min/sigma_max of J_3i
  int evaluations = 0;           // poses tried
};

// B_R_P = I and p searched around the platform's centred position: x, y at the
// centroid of the legs' base points (origins of their first frames), z on 25
// heights from that centroid up to the legs' size above it (24 below it when
// none above counts); the best pose of the grid is refined by a compass search
// in x, y, z within one grid step of it. A pose counts when runtime::inverse_geometry accepts it (every
// leg reached within its joint ranges, no leg or parallel singularity); its
// score, maximised, is the legs' smallest sigma_min/sigma_max of J_3i.
// Throws input_error "<source>: home: missing, and no platform pose ..." when
// no pose of the grid counts.
reference_pose automatic_reference_pose(const mechanism_description& m);

// "the config's home pose p = (...) m, phi = (...) rad" or "the automatic
// reference pose (no home in the config) p = (...) m, B_R_P = I", for the
// reports; `automatic` says which.
std::string describe_reference_pose(const std::array<double, 6>& pose, bool automatic);

}  // namespace pkmdyn::gen
