#include "pkmdyn/generator/reference_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"

namespace pkmdyn::gen {

namespace {

constexpr int grid_steps = 24;  // heights centre +- span k / grid_steps

// The score of a pose with B_R_P = I, or nothing when the runtime refuses it.
std::optional<double> score_at(const mechanism_description& m, const Eigen::Vector3d& p) {
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  try {
    // inverse_geometry refuses unreachable, out-of-range, leg- and parallel-singular poses.
    const std::vector<Eigen::Vector3d> q = runtime::inverse_geometry(m, R, p);
    double worst = 1.0;
    for (std::size_t i = 0; i < m.legs.size(); ++i)
      worst = std::min(worst, runtime::leg_sigma_ratio(m, static_cast<int>(i), q[i]));
    if (!std::isfinite(worst) || !(worst > 0.0)) return std::nullopt;
    return worst;
  } catch (const kinematics_error&) {
    return std::nullopt;
  }
}

std::string number_text(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", x);
  return s;
}

}  // namespace

reference_pose automatic_reference_pose(const mechanism_description& m) {
  // The centroid of the base points and the largest reach of a leg: every
  // length of its KK table, the ends of its prismatic ranges, its tip, plus
  // the largest vertex radius (the platform origin is that far from a vertex).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double span = 0.0, vertex_radius = 0.0;
  for (const auto& leg : m.legs) {
    const joint_description& j0 = leg.joints.at(0);
    const double q0 = j0.type == joint_type::prismatic && j0.range ? 0.5 * ((*j0.range)[0] + (*j0.range)[1]) : 0.0;
    centre += runtime::kk_transform(j0, q0).translation();
    double s = std::hypot(leg.tip[0], leg.tip[1], leg.tip[2]);
    for (const auto& j : leg.joints) {
      s += std::fabs(j.b) + std::fabs(j.d) + std::fabs(j.r);
      if (j.type == joint_type::prismatic && j.range) s += std::max(std::fabs((*j.range)[0]), std::fabs((*j.range)[1]));
    }
    span = std::max(span, s);
  }
  for (const auto& v : m.vertices) vertex_radius = std::max(vertex_radius, std::hypot(v[0], v[1], v[2]));
  centre /= static_cast<double>(std::max<std::size_t>(m.legs.size(), 1));
  span += vertex_radius;
  for (int k = 0; k < 3; ++k)  // symmetric legs: a centroid of 1e-17 is 0
    if (std::fabs(centre[k]) < 1e-12 * span) centre[k] = 0.0;

  reference_pose best;
  std::optional<Eigen::Vector3d> at;
  // Heights above the base points first (where MEPaM's, the Gough-Stewart's
  // and the hexapod's homes are); below them only when none above qualifies.
  for (int side : {1, -1}) {
    for (int k = side > 0 ? 0 : 1; k <= grid_steps; ++k) {
      const Eigen::Vector3d p = centre + Eigen::Vector3d(0, 0, side * span * k / grid_steps);
      ++best.evaluations;
      const auto s = score_at(m, p);
      if (s && *s > best.score) {
        best.score = *s;
        at = p;
      }
    }
    if (at) break;
  }
  if (!at)
    throw input_error(m.source + ": home: missing, and no platform pose with B_R_P = I at x, y = (" +
                      number_text(centre[0]) + ", " + number_text(centre[1]) + ") m and z from " +
                      number_text(centre[2] - span) + " to " + number_text(centre[2] + span) +
                      " m reaches every leg within its joint ranges away from leg and parallel singularities; "
                      "give a home pose");
  // Compass search from the best height, within one grid step of it in each
  // coordinate (the pose stays centred): move while a step improves the
  // score, halve the step when none does.
  const double grid = span / grid_steps;
  const Eigen::Vector3d start = *at;
  for (double step = 0.5 * grid; step > 1e-4 * grid && best.evaluations < 5000;) {
    bool moved = false;
    for (int axis = 0; axis < 3 && !moved; ++axis)
      for (double sign : {1.0, -1.0}) {
        Eigen::Vector3d p = *at;
        p[axis] += sign * step;
        if (std::fabs(p[axis] - start[axis]) > grid) continue;
        ++best.evaluations;
        const auto s = score_at(m, p);
        if (s && *s > best.score) {
          best.score = *s;
          at = p;
          moved = true;
          break;
        }
      }
    if (!moved) step *= 0.5;
  }
  for (int k = 0; k < 3; ++k)
    if (std::fabs((*at)[k]) < 1e-12 * span) (*at)[k] = 0.0;
  best.pose = {(*at)[0], (*at)[1], (*at)[2], 0.0, 0.0, 0.0};
  return best;
}

std::string describe_reference_pose(const std::array<double, 6>& pose, bool automatic) {
  const std::string p = "p = (" + number_text(pose[0]) + ", " + number_text(pose[1]) + ", " + number_text(pose[2]) + ") m";
  if (automatic) return "the automatic reference pose (the config has no home): " + p + ", B_R_P = I";
  return "the config's home pose: " + p + ", phi = (" + number_text(pose[3]) + ", " + number_text(pose[4]) + ", " +
         number_text(pose[5]) + ") rad";
}

}  // namespace pkmdyn::gen
