// Small vector algebra on any scalar (double, or the generator's expressions),
// and the frame of a leg's first joint at zero: what the leg types' formulas
// are written with. Nothing is named here; the formulas name each step
// through their ops (see leg_type.hpp).
#pragma once

#include <array>

#include "pkmdyn/description.hpp"

namespace pkmdyn::legs {

template <class S>
using vec = std::array<S, 3>;
template <class S>
using mat = std::array<S, 9>;  // row-major

template <class S>
vec<S> sub(const vec<S>& a, const vec<S>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

template <class S>
S dot(const vec<S>& a, const vec<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class S>
vec<S> mul(const mat<S>& m, const vec<S>& v) {
  vec<S> r;
  for (int i = 0; i < 3; ++i) r[i] = m[3 * i] * v[0] + m[3 * i + 1] * v[1] + m[3 * i + 2] * v[2];
  return r;
}

// m^T v
template <class S>
vec<S> mul_t(const mat<S>& m, const vec<S>& v) {
  vec<S> r;
  for (int i = 0; i < 3; ++i) r[i] = m[i] * v[0] + m[3 + i] * v[1] + m[6 + i] * v[2];
  return r;
}

template <class S>
mat<S> mul(const mat<S>& a, const mat<S>& b) {
  mat<S> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return r;
}

template <class S>
mat<S> rot_z(const S& c, const S& s) {
  return {c, -s, S(0), s, c, S(0), S(0), S(0), S(1)};
}

template <class S>
mat<S> rot_x(const S& c, const S& s) {
  return {S(1), S(0), S(0), S(0), c, -s, S(0), s, c};
}

template <class S>
struct frame {
  mat<S> R;  // orientation in the antecedent frame
  vec<S> o;  // origin in the antecedent frame
};

// Frame of a joint with its variable at zero, in its antecedent:
// Rz(gamma) Tz(b) Rx(alpha) Tx(d) Tz(r) (r: the constant part of a revolute
// joint; a prismatic joint's variable adds along the returned z).
template <class Ops, class Joint>
frame<typename Ops::scalar> zero_frame(Ops& o, const Joint& j) {
  using S = typename Ops::scalar;
  const S cg = o.cos(j.gamma), sg = o.sin(j.gamma), ca = o.cos(j.alpha), sa = o.sin(j.alpha);
  const S b = j.b, d = j.d, r = j.type == joint_type::revolute ? S(j.r) : S(0);
  const mat<S> Rz = rot_z(cg, sg);
  return {mul(Rz, rot_x(ca, sa)), mul(Rz, vec<S>{d, -sa * r, b + ca * r})};
}

}  // namespace pkmdyn::legs
