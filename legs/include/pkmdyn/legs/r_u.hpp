// The R-U leg (rotary hexapod, 6-RUS): a crank about joint 1's axis carries a
// universal joint (joints 2, 3) at C, off that axis; a rod of fixed length
// |s| from C to the vertex, tip [s, 0, 0].
#pragma once

#include <cmath>
#include <string>

#include "pkmdyn/legs/algebra.hpp"
#include "pkmdyn/legs/structure.hpp"
#include "pkmdyn/legs/universal.hpp"

namespace pkmdyn::legs::r_u {

inline constexpr const char* name = "R-U";

// Empty when `leg` is of this type, else why not.
inline std::string mismatch(const leg_description& leg) {
  const auto& j = leg.joints;
  if (!(j[0].type == joint_type::revolute && j[1].type == joint_type::revolute && j[2].type == joint_type::revolute))
    return "its joints are not R, R, R";
  if (const std::string why = universal::mismatch(leg); !why.empty()) return why;
  // C's distance from axis 1 is that of frame 2's origin: Rz(gamma2) keeps it.
  const double c_x = j[1].d, c_y = -std::sin(j[1].alpha.value) * j[1].r;
  if (is_zero(std::hypot(c_x, c_y))) return "the U lies on the crank's axis (joint 2: d and r sin alpha both 0)";
  return "";
}

// Joint values (q1, q2, q3) of a leg whose vertex is at `vertex` (in B). With
// y the vertex and C the U's centre in frame 1 at q1 = 0, |y - Rz(q1) C| = |s|
// is a cos q1 + b sin q1 = c; kappa = c / sqrt(a^2 + b^2) is the cosine of
// the angle delta between the crank and the vertex seen along axis 1, and
// `elbow` the sign of z1 . (C x (v - C)) = -sqrt(a^2 + b^2) sin delta.
// q1 = atan2(b, a) + delta, written as one atan2 of rho sin q1, rho cos q1.
template <class Ops, class Leg>
std::array<typename Ops::scalar, 3> inverse_geometry(Ops& o, const Leg& leg, const vec<typename Ops::scalar>& vertex,
                                                     int leg_index) {
  using S = typename Ops::scalar;
  const frame<S> F1 = zero_frame(o, leg.joints[0]);
  const frame<S> F2 = zero_frame(o, leg.joints[1]);
  const vec<S>& c = F2.o;
  const S s = leg.tip[0];
  const vec<S> y = o.name(mul_t(F1.R, o.name(sub(vertex, F1.o))));
  const S a = o.name(y[0] * c[0] + y[1] * c[1]), b = o.name(y[1] * c[0] - y[0] * c[1]);
  const S rhs = o.name(S(0.5) * (dot(y, y) + dot(c, c) - s * s) - y[2] * c[2]);
  const S inv_rho = o.name(o.inverse(o.sqrt(o.name(a * a + b * b))));
  const S kappa = o.check_cosine(o.name(rhs * inv_rho), leg_index);
  const S sd = o.name(S(-leg.elbow) * o.sqrt(o.name(S(1) - kappa * kappa)));
  const S rho_s = o.name(b * kappa + a * sd), rho_c = o.name(a * kappa - b * sd);
  const S s1 = o.name(rho_s * inv_rho), c1 = o.name(rho_c * inv_rho);
  const S q1 = o.angle(o.name(o.atan2(rho_s, rho_c)), s1, c1);
  o.check_range(q1, leg.joints[0].range, leg_index, 0);
  // C -> vertex in frame 1, then in frame 2 at q2 = 0.
  const vec<S> w1 = o.name(vec<S>{c1 * y[0] + s1 * y[1] - c[0], c1 * y[1] - s1 * y[0] - c[1], y[2] - c[2]});
  const std::array<S, 2> u = universal::angles(o, leg, o.name(mul_t(F2.R, w1)));
  return {q1, u[0], u[1]};
}

// Distances to this leg's limits at joint values q, from delta (above): the
// reach 1 - |cos delta| (0: the rod in the crank's plane, stretched or folded
// over it) and the knee's |sin delta| (0: the two branches meet).
inline leg_margins margins(const leg_description& leg, const std::array<double, 3>& q) {
  const universal::rod r = universal::rod_in_frame_1(leg, q);
  const double vx = r.c[0] + r.w[0], vy = r.c[1] + r.w[1];
  const double n = std::hypot(r.c[0], r.c[1]) * std::hypot(vx, vy);
  if (!(n > 0)) return {0, 0};
  return {1 - std::abs(r.c[0] * vx + r.c[1] * vy) / n, std::abs(r.c[0] * vy - r.c[1] * vx) / n};
}
inline constexpr const char* reach_text = "1 - |cos delta| of the crank and the vertex about axis 1";
inline constexpr const char* branch_text = "|sin delta| of the knee";

// The elbow sign the joint values are on: that of z1 . (C x (v - C)).
inline int branch_of(const leg_description& leg, const std::array<double, 3>& q) {
  const universal::rod r = universal::rod_in_frame_1(leg, q);
  return r.c[0] * r.w[1] - r.c[1] * r.w[0] >= 0 ? 1 : -1;
}

}  // namespace pkmdyn::legs::r_u
