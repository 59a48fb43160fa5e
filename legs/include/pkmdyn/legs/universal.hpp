// The universal joint that joints 2 and 3 of an R-U or P-U leg form: joint 3
// meets joint 2 at right angles at frame 2's origin C, and the vertex lies on
// frame 3's x axis, at tip [s, 0, 0]. Both leg types place C first (a crank,
// a slider) and then turn the U towards the vertex with the angles below.
#pragma once

#include <cmath>
#include <string>

#include "pkmdyn/legs/algebra.hpp"
#include "pkmdyn/legs/structure.hpp"

namespace pkmdyn::legs::universal {

// Empty when joints 2, 3 and the tip make such a U, else why not. With the
// tip on x_3 the leg is perpendicular to both U axes at the zero
// configuration, as the U rule needs (general-legs.md section 1).
inline std::string mismatch(const leg_description& leg) {
  const auto& j = leg.joints;
  if (!(j[1].type == joint_type::revolute && j[2].type == joint_type::revolute)) return "joints 2 and 3 are not R, R";
  if (!is_zero(j[2].b) || !is_zero(j[2].d) || !is_zero(j[2].r) || !is_quarter_turn(j[2].alpha))
    return "joints 2 and 3 do not form an orthogonal U at frame 2's origin (joint 3: b = d = r = 0, alpha = +-pi/2)";
  if (is_zero(leg.tip[0]) || !is_zero(leg.tip[1]) || !is_zero(leg.tip[2]))
    return "the vertex is not on frame 3's x axis away from the U (tip must be [L, 0, 0], L non-zero), so the leg "
           "does not point away from both U axes at its zero configuration";
  return "";
}

// The U angles (q2, q3) that put the vertex at w, the vector from C to the
// vertex in frame 2 at q2 = 0. There
//   w = s (cos(q2 + gamma3) cos q3, sin(q2 + gamma3) cos q3, sin(alpha3) sin q3),
// and the U rule takes cos q3 > 0: q2's atan2 arguments are scaled by s, q3's
// by |s| (its second one is |s| times the positive n below).
template <class Ops, class Leg>
std::array<typename Ops::scalar, 2> angles(Ops& o, const Leg& leg, const vec<typename Ops::scalar>& w) {
  using S = typename Ops::scalar;
  const auto& j3 = leg.joints[2];
  const S s = leg.tip[0];
  const S cg = o.cos(j3.gamma), sg = o.sin(j3.gamma);
  const S u = o.name(cg * w[0] + sg * w[1]), v = o.name(cg * w[1] - sg * w[0]);
  // Both atan2s' points lie at radius |s| n and |s| m, n = |(u, v)| = |(w0, w1)|
  // and m = |w|: their sines and cosines are the ratios, signed by s.
  const S abs_s = o.sqrt(s * s);
  const S sign = o.name(s * o.inverse(abs_s));
  const S n = o.name(o.sqrt(o.name(w[0] * w[0] + w[1] * w[1])));
  const S m = o.name(o.sqrt(o.name(n * n + w[2] * w[2])));
  const S sz = o.sin(j3.alpha) * w[2];
  const S inv_n = o.name(o.inverse(n)), inv_m = o.name(o.inverse(m));
  const S q2 = o.angle(o.name(o.atan2(s * v, s * u)), o.name(sign * v * inv_n), o.name(sign * u * inv_n));
  const S q3 = o.angle(o.name(o.atan2(s * sz, abs_s * n)), o.name(sign * sz * inv_m), o.name(n * inv_m));
  return {q2, q3};
}

// KK angles' sin and cos on doubles, for the margins (no exactness needed).
struct double_ops {
  using scalar = double;
  double cos(const angle& a) const { return std::cos(a.value); }
  double sin(const angle& a) const { return std::sin(a.value); }
};

// The vector from C to the vertex in frame 1, and C in frame 1, at U angles
// q2, q3 (frame 1 moves with joint 1, so neither depends on q1).
struct rod {
  vec<double> c;  // C in frame 1
  vec<double> w;  // C -> vertex in frame 1
};
inline rod rod_in_frame_1(const leg_description& leg, const std::array<double, 3>& q) {
  double_ops o;
  const frame<double> F2 = zero_frame(o, leg.joints[1]), F3 = zero_frame(o, leg.joints[2]);
  const mat<double> R = mul(mul(F2.R, rot_z(std::cos(q[1]), std::sin(q[1]))),
                            mul(F3.R, rot_z(std::cos(q[2]), std::sin(q[2]))));
  return {F2.o, mul(R, vec<double>{leg.tip[0], leg.tip[1], leg.tip[2]})};
}

}  // namespace pkmdyn::legs::universal
