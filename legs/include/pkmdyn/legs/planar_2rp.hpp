// The 2R-P leg (MEPaM): R, R with parallel axes, P along them. A planar
// two-link arm in the first joint's plane, then the prismatic length.
#pragma once

#include <string>

#include "pkmdyn/legs/algebra.hpp"
#include "pkmdyn/legs/structure.hpp"

namespace pkmdyn::legs::planar_2rp {

inline constexpr const char* name = "2R-P";

// Empty when `leg` is of this type, else why not.
inline std::string mismatch(const leg_description& leg) {
  const auto& j = leg.joints;
  if (!(j[0].type == joint_type::revolute && j[1].type == joint_type::revolute && j[2].type == joint_type::prismatic))
    return "its joints are not R, R, P";
  if (!is_zero(j[1].gamma) || !is_zero(j[1].b) || !is_zero(j[1].alpha))
    return "joint 2's axis is not parallel to joint 1's (gamma, b, alpha of joint 2 must be 0)";
  if (!is_zero(j[2].gamma) || !is_zero(j[2].b) || !is_multiple_of_pi(j[2].alpha))
    return "joint 3 does not slide along the revolute axes (gamma, b of joint 3 must be 0, alpha 0 or pi)";
  if (is_zero(j[1].d) || is_zero(j[2].d)) return "the arm has a zero link (d of joints 2 and 3 must be non-zero)";
  if (!is_zero(leg.tip)) return "its vertex is frame 3's origin (tip must be [0, 0, 0])";
  return "";
}

// Joint values (beta_a, beta_b, l) of a leg whose vertex is at `vertex` (in
// B). Branch: `elbow` is the sign of sin beta_b. Ops (leg_type.hpp) name the
// steps and check the reach (|cos beta_b| <= 1) and the slider's range.
template <class Ops, class Leg>
std::array<typename Ops::scalar, 3> inverse_geometry(Ops& o, const Leg& leg, const vec<typename Ops::scalar>& vertex,
                                                     int leg_index) {
  using S = typename Ops::scalar;
  const frame<S> F = zero_frame(o, leg.joints[0]);
  // The vertex in frame 1 at beta_a = 0: Rz(beta_a) turns it, Tz leaves z alone.
  const vec<S> x = o.name(mul_t(F.R, o.name(sub(vertex, F.o))));
  const S d2 = leg.joints[1].d, d3 = leg.joints[2].d, r2 = leg.joints[1].r;
  const S l = o.name(o.cos(leg.joints[2].alpha) * (x[2] - r2));
  o.check_range(l, leg.joints[2].range, leg_index, 2);
  const S rr = o.name(x[0] * x[0] + x[1] * x[1]);
  const S cb = o.check_cosine(o.name((rr - d2 * d2 - d3 * d3) * o.inverse(S(2) * d2 * d3)), leg_index);
  const S e = S(leg.elbow);
  const S sb = o.name(e * o.sqrt(o.name(S(1) - cb * cb)));
  // e acos(cb), written as the atan2 whose sine and cosine are sb and cb.
  const S beta_b = o.angle(o.name(o.atan2(sb, cb)), sb, cb);
  // beta_a = atan2(x1, x0) - atan2(Q, P), one atan2 of the difference
  // formulas (in (-pi, pi]): both points lie at radius sqrt(rr) (P^2 + Q^2 = rr
  // by cb's definition), so those over rr are its sine and cosine.
  const S P = o.name(d2 + d3 * cb), Q = o.name(d3 * sb);
  const S sa = o.name(x[1] * P - x[0] * Q), ca = o.name(x[0] * P + x[1] * Q);
  const S inv_rr = o.name(o.inverse(rr));
  const S beta_a = o.angle(o.name(o.atan2(sa, ca)), o.name(sa * inv_rr), o.name(ca * inv_rr));
  return {beta_a, beta_b, l};
}

// Distances to this leg's limits at joint values q: the reach 1 - |cos beta_b|
// (0: arm stretched or folded) and the elbow's |sin beta_b| (0: the branches meet).
inline leg_margins margins(const std::array<double, 3>& q) {
  return {1 - std::abs(std::cos(q[1])), std::abs(std::sin(q[1]))};
}
inline constexpr const char* reach_text = "1 - |cos beta_b|";
inline constexpr const char* branch_text = "|sin beta_b|";

// The elbow sign the joint values are on.
inline int branch_of(const std::array<double, 3>& q) { return std::sin(q[1]) >= 0 ? 1 : -1; }

}  // namespace pkmdyn::legs::planar_2rp
