// The assembly branch general-legs.md section 1-2 fixes for each leg type,
// written here from the spec for the oracle (the library has its own): which of
// a leg's inverse-geometry solutions the models mean.
#pragma once

#include <array>

#include <Eigen/Core>

#include "pkmdyn/description.hpp"

namespace pkmdyn::reference::detail {

// A joint's axis in B at the configuration being checked (MuJoCo's xanchor, xaxis).
struct joint_line {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

struct branch_verdict {
  bool typed = false;      // the leg is one of the four types, whose rule is binding
  bool on_branch = false;  // q is the branch meant (untyped legs: the preferred one)
};

// For a leg at joint values q (rad or m, KK order) with its joint axes there and
// its vertex v (B): the four types' rules, and the universal-joint rule on every
// U pair. An untyped leg prefers sign(sin(its second revolute angle)) = elbow.
branch_verdict check_branch(const leg_description& leg, const std::array<double, 3>& q,
                            const std::array<joint_line, 3>& axes, const Eigen::Vector3d& v);

}  // namespace pkmdyn::reference::detail
