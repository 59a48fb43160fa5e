// Branch rules of the oracle; see branch_rules.hpp.
#include "branch_rules.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace pkmdyn::reference::detail {
namespace {

bool revolute(const joint_description& j) { return j.type == joint_type::revolute; }

// Joint k+1's axis from joint k's: Rz(gamma) Tz(b) Rx(alpha) Tx(d), so the two
// are parallel when sin(alpha) = 0 and intersect when d = 0 otherwise.
bool parallel_to_previous(const joint_description& next) { return std::abs(std::sin(next.alpha.value)) < 1e-12; }
bool universal(const leg_description& leg, int k) {
  return revolute(leg.joints[k]) && revolute(leg.joints[k + 1]) && leg.joints[k + 1].d == 0.0 &&
         !parallel_to_previous(leg.joints[k + 1]);
}

// The point where two intersecting axes meet (the closest point of the second
// line to the first).
Eigen::Vector3d meeting_point(const joint_line& a, const joint_line& b) {
  const Eigen::Vector3d w = b.anchor - a.anchor;
  const double ab = a.axis.dot(b.axis);
  const double denom = 1.0 - ab * ab;
  const double s = (ab * w.dot(a.axis) - w.dot(b.axis)) / denom;  // along b
  return b.anchor + s * b.axis;
}

// Universal joint: of the two angle pairs, the one whose second angle lies in (-pi/2, pi/2).
bool u_rule(double second) { return std::cos(second) > 0.0; }

}  // namespace

branch_verdict check_branch(const leg_description& leg, const std::array<double, 3>& q,
                            const std::array<joint_line, 3>& axes, const Eigen::Vector3d& v) {
  const auto& j = leg.joints;
  const bool p1 = !revolute(j[0]), p3 = !revolute(j[2]);
  branch_verdict r;
  r.typed = true;
  if (revolute(j[0]) && revolute(j[1]) && parallel_to_previous(j[1]) && p3 && parallel_to_previous(j[2])) {
    // 2R-P planar: sign of sin of the elbow angle about z2.
    r.on_branch = leg.elbow * std::sin(q[1] + j[2].gamma.value) > 0.0;
  } else if (universal(leg, 0) && p3) {
    // U-P: the spherical joint ahead of U along the prismatic axis.
    const Eigen::Vector3d c = meeting_point(axes[0], axes[1]);
    r.on_branch = u_rule(q[1]) && (v - c).dot(axes[2].axis) > 0.0;
  } else if (revolute(j[0]) && universal(leg, 1)) {
    // R-U: the knee's turn about the crank axis, z1 . ((C - O1) x (v - C)).
    const Eigen::Vector3d c = meeting_point(axes[1], axes[2]);
    r.on_branch = u_rule(q[2]) && leg.elbow * axes[0].axis.dot((c - axes[0].anchor).cross(v - c)) > 0.0;
  } else if (p1 && universal(leg, 1)) {
    // P-U: the rod forward (elbow 1) or backward along the rail, z1 . (v - C).
    const Eigen::Vector3d c = meeting_point(axes[1], axes[2]);
    r.on_branch = u_rule(q[2]) && leg.elbow * axes[0].axis.dot(v - c) > 0.0;
  } else {
    r.typed = false;
    r.on_branch = true;
    for (int k = 0; k < 2; ++k)
      if (universal(leg, k)) r.on_branch = r.on_branch && u_rule(q[k + 1]);
    for (int k = 0, nr = 0; k < 3; ++k)
      if (revolute(j[k]) && ++nr == 2) r.on_branch = r.on_branch && std::sin(q[k]) * leg.elbow > 0.0;
  }
  return r;
}

}  // namespace pkmdyn::reference::detail
