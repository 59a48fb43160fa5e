// The U-P leg (Gough–Stewart): R, R meeting at a universal joint U fixed in
// the leg's base frame, then P along a line through U to the vertex.
#pragma once

#include <limits>
#include <string>

#include "pkmdyn/legs/algebra.hpp"
#include "pkmdyn/legs/structure.hpp"

namespace pkmdyn::legs::u_p {

inline constexpr const char* name = "U-P";

// Empty when `leg` is of this type, else why not. The U is orthogonal and the
// leg, at its zero configuration, perpendicular to both U axes (the U rule's
// precondition, general-legs.md section 1).
inline std::string mismatch(const leg_description& leg) {
  const auto& j = leg.joints;
  if (!(j[0].type == joint_type::revolute && j[1].type == joint_type::revolute && j[2].type == joint_type::prismatic))
    return "its joints are not R, R, P";
  if (!is_zero(j[1].d) || !is_zero(j[1].r) || !is_quarter_turn(j[1].alpha))
    return "joints 1 and 2 do not form an orthogonal U at frame 2's origin (joint 2: d = 0, r = 0, alpha = +-pi/2)";
  if (!is_zero(j[2].d) || !is_zero(j[2].b))
    return "the prismatic axis does not pass through the U (joint 3: d = 0, b = 0)";
  if (!is_quarter_turn(j[2].alpha) || !is_quarter_turn(j[2].gamma))
    return "at the zero configuration the leg is not perpendicular to both U axes (joint 3: alpha and gamma = +-pi/2)";
  if (!is_zero(leg.tip[0]) || !is_zero(leg.tip[1]))
    return "its vertex is not on the prismatic axis (tip must be [0, 0, t])";
  return "";
}

// Joint values (q1, q2, l) of a leg whose vertex is at `vertex` (in B), tip
// [0, 0, t] on the axis: the vertex is l + t from U. The
// leg is U + l s z2-axis turned: x2 = s Rz(q1 + gamma2) Rx(alpha2) (cos q2,
// sin q2, 0) with s = sin gamma3 sin alpha3. Branch rule: of the two U angle
// pairs, the one with cos q2 > 0, and l > 0 (the vertex ahead of U along z3).
template <class Ops, class Leg>
std::array<typename Ops::scalar, 3> inverse_geometry(Ops& o, const Leg& leg, const vec<typename Ops::scalar>& vertex,
                                                     int leg_index) {
  using S = typename Ops::scalar;
  const frame<S> F = zero_frame(o, leg.joints[0]);
  const S b2 = leg.joints[1].b;
  // U to the vertex, in frame 1 at q1 = 0 (U lies on joint 1's axis, b2 along it).
  const vec<S> y = o.name(mul_t(F.R, o.name(sub(vertex, F.o))));
  const S z = o.name(y[2] - b2);
  const S cg = o.cos(leg.joints[1].gamma), sg = o.sin(leg.joints[1].gamma);
  const S s = o.sin(leg.joints[2].gamma) * o.sin(leg.joints[2].alpha);
  // The horizontal part turned back by gamma2: its angle is q1.
  const S u = o.name(cg * y[0] + sg * y[1]), w = o.name(cg * y[1] - sg * y[0]);
  const S rr = o.name(u * u + w * w);
  const S n = o.name(o.sqrt(rr)), L = o.name(o.sqrt(o.name(rr + z * z)));
  const S l = o.name(L - S(leg.tip[2]));
  o.check_range(l, leg.joints[2].range, leg_index, 2);
  // s and sin alpha2 are +-1: the atan2 arguments lie at radius n and L.
  const S sz = o.sin(leg.joints[1].alpha) * s * z;
  const S inv_n = o.name(o.inverse(n)), inv_L = o.name(o.inverse(L));
  const S q1 = o.angle(o.name(o.atan2(s * w, s * u)), o.name(s * w * inv_n), o.name(s * u * inv_n));
  const S q2 = o.angle(o.name(o.atan2(sz, n)), o.name(sz * inv_L), o.name(n * inv_L));
  return {q1, q2, l};
}

// Distances to this leg's limits at joint values q: reach is unbounded (the
// slider's range is checked apart); branch: cos q2 (0 where the U locks and
// its two angle pairs meet).
inline leg_margins margins(const std::array<double, 3>& q) {
  return {std::numeric_limits<double>::infinity(), std::cos(q[1])};
}
inline constexpr const char* reach_text = "";
inline constexpr const char* branch_text = "cos q2 of the U";
inline int branch_of(const std::array<double, 3>&) { return 1; }

}  // namespace pkmdyn::legs::u_p
