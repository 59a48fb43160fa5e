// The P-U leg (Hexaglide, 6-PUS): a slider along joint 1's axis carries a
// universal joint (joints 2, 3) at C; a rod of fixed length |s| from C to the
// vertex, tip [s, 0, 0].
#pragma once

#include <cmath>
#include <string>

#include "pkmdyn/legs/algebra.hpp"
#include "pkmdyn/legs/structure.hpp"
#include "pkmdyn/legs/universal.hpp"

namespace pkmdyn::legs::p_u {

inline constexpr const char* name = "P-U";

// Empty when `leg` is of this type, else why not.
inline std::string mismatch(const leg_description& leg) {
  const auto& j = leg.joints;
  if (!(j[0].type == joint_type::prismatic && j[1].type == joint_type::revolute && j[2].type == joint_type::revolute))
    return "its joints are not P, R, R";
  return universal::mismatch(leg);
}

// Joint values (q1, q2, q3) of a leg whose vertex is at `vertex` (in B). In
// frame 1 at q1 = 0 (with its constant theta) C sits at q1 z1 + c, so with
// w0 = y - c: q1 = w0_z - elbow sqrt(s^2 - w0_x^2 - w0_y^2); `elbow` is the
// sign of z1 . (v - C), +1 with the rod pointing forward along the rail.
template <class Ops, class Leg>
std::array<typename Ops::scalar, 3> inverse_geometry(Ops& o, const Leg& leg, const vec<typename Ops::scalar>& vertex,
                                                     int leg_index) {
  using S = typename Ops::scalar;
  const auto& j1 = leg.joints[0];
  const frame<S> F1 = zero_frame(o, j1);
  const frame<S> F2 = zero_frame(o, leg.joints[1]);
  const S s = leg.tip[0];
  const mat<S> R1 = mul(F1.R, rot_z(o.cos(j1.theta), o.sin(j1.theta)));
  const vec<S> w0 = o.name(sub(o.name(mul_t(R1, o.name(sub(vertex, F1.o)))), F2.o));
  const S ss = s * s;
  const S rr = o.name(w0[0] * w0[0] + w0[1] * w0[1]);
  // The rod reaches the rail's line of C when (w0_x^2 + w0_y^2) / s^2 <= 1.
  const S x = o.check_cosine(o.name(rr * o.inverse(ss)), leg_index);
  const S h = o.name(S(leg.elbow) * o.sqrt(o.name(ss * o.name(S(1) - x))));
  const S q1 = o.name(w0[2] - h);
  o.check_range(q1, j1.range, leg_index, 0);
  const std::array<S, 2> u = universal::angles(o, leg, o.name(mul_t(F2.R, vec<S>{w0[0], w0[1], h})));
  return {q1, u[0], u[1]};
}

// Distances to this leg's limits at joint values q: the reach 1 - rho / |s|
// (rho: C -> vertex across the rail) and the branch |z1 . (v - C)| / |s|, 0
// where the rod is square to the rail and the two branches meet.
inline leg_margins margins(const leg_description& leg, const std::array<double, 3>& q) {
  const universal::rod r = universal::rod_in_frame_1(leg, q);
  const double L = std::abs(leg.tip[0]);
  return {1 - std::hypot(r.w[0], r.w[1]) / L, std::abs(r.w[2]) / L};
}
inline constexpr const char* reach_text = "1 - rho / L of the rod across the rail";
inline constexpr const char* branch_text = "|z1 . (v - C)| / L of the rod along the rail";

// The elbow sign the joint values are on: that of z1 . (v - C).
inline int branch_of(const leg_description& leg, const std::array<double, 3>& q) {
  return universal::rod_in_frame_1(leg, q).w[2] >= 0 ? 1 : -1;
}

}  // namespace pkmdyn::legs::p_u
