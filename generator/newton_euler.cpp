#include "pkmdyn/generator/newton_euler.hpp"

namespace pkmdyn::gen {

namespace {
vec3 inertia_times(const chi_vector& c, const vec3& w) {
  return {c[0] * w[0] + c[1] * w[1] + c[2] * w[2], c[1] * w[0] + c[3] * w[1] + c[4] * w[2],
          c[2] * w[0] + c[4] * w[1] + c[5] * w[2]};
}
}  // namespace

wrench body_wrench(program& p, const chi_vector& chi, const body_motion& m) {
  const vec3 eta = {chi[6], chi[7], chi[8]};
  const ex mass = chi[9];
  // omega x eta and J omega stay unnamed: where omega lies along one axis (a
  // planar chain), GiNaC folds omega x (omega x eta) and omega x J omega into
  // omega_z^2 times parameters, one square shared by both; elsewhere the
  // lowering still shares the inner sums.
  wrench out;
  out.f = p.name(mass * m.vd + cross(m.wd, eta) + cross(m.w, cross(m.w, eta)));
  out.n = p.name(inertia_times(chi, m.wd) + cross(m.w, inertia_times(chi, m.w)) + cross(eta, m.vd));
  return out;
}

namespace {
// Body j's own wrench is cheaper in its parent's frame where its joint turns
// about the parent's z axis and its inertia has only ZZ (a planar chain with
// grouped parameters): rotating MX, MY costs what rotating the acceleration in
// costs, and the wrench then needs no rotation back.
bool wrench_in_parent_frame(const sym_leg& leg, const leg_frames& f, int j) {
  if (j < 1 || leg.joints[j].type != joint_type::revolute) return false;
  const vec3 z = column(f.local[j].R, 2);
  if (!z[0].is_zero() || !z[1].is_zero() || !(z[2] - 1).is_zero()) return false;
  for (int k = 0; k < 5; ++k)
    if (!leg.chi[j][k].is_zero()) return false;
  return true;
}

// chi of a body, its first moment and inertia written in the parent frame.
chi_vector rotated_parameters(const chi_vector& c, const mat3& R) {
  const vec3 m = mul(R, vec3{c[6], c[7], c[8]});
  const mat3 I = {c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5]};
  mat3 Rt;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rt[3 * a + b] = R[3 * b + a];
  const mat3 J = mul(mul(R, I), Rt);
  return {J[0].expand(), J[1].expand(), J[2].expand(), J[4].expand(), J[5].expand(), J[8].expand(),
          m[0], m[1], m[2], c[9]};
}
}  // namespace

joint_values leg_inverse_dynamics(program& p, const sym_leg& leg, const leg_frames& f,
                                  const std::array<body_motion, 3>& motion, const joint_values& qd,
                                  const joint_values& qdd) {
  joint_values h;
  // The wrench of bodies j..2 about the origin of frame j, in frame j, or in
  // frame j - 1 where body j's own wrench was taken there.
  vec3 F = {0, 0, 0}, N = {0, 0, 0};
  bool in_parent = false;
  for (int j = 2; j >= 0; --j) {
    vec3 Fc = {0, 0, 0}, Nc = {0, 0, 0};  // the children's, about O_j, in frame j
    if (j < 2) {
      Fc = in_parent ? F : p.name(mul(f.local[j + 1].R, F));
      Nc = in_parent ? N : p.name(mul(f.local[j + 1].R, N));
      Nc = Nc + cross(f.local[j + 1].p, Fc);
    }
    if (wrench_in_parent_frame(leg, f, j)) {
      // Body j's motion in frame j - 1, as leg_motion forms it before rotating.
      const body_motion& prev = motion[j - 1];
      const vec3 z_qd = {0, 0, qd[j]};
      body_motion m;
      m.w = p.name(prev.w + z_qd);
      m.wd = p.name(prev.wd + vec3{0, 0, qdd[j]} + cross(prev.w, z_qd));
      m.vd = child_origin_acceleration(p, prev, f.local[j].p);
      const wrench w = body_wrench(p, rotated_parameters(leg.chi[j], f.local[j].R), m);
      F = p.name(w.f + mul(f.local[j].R, Fc));
      N = p.name(w.n + mul(f.local[j].R, Nc));
      in_parent = true;
    } else {
      const wrench w = body_wrench(p, leg.chi[j], motion[j]);
      F = p.name(w.f + Fc);
      N = p.name(w.n + Nc);
      in_parent = false;
    }
    // Along joint j's axis: z of frame j, also z of frame j - 1 in the first case.
    h[j] = leg.joints[j].type == joint_type::revolute ? N[2] : F[2];
  }
  return h;
}

wrench platform_wrench(program& p, const chi_vector& chi, const platform_motion& m, const vec3& gravity,
                       const std::array<ex, 6>& ext) {
  // The force in B, from the first moment rotated into B (c_B = B_R_P eta):
  // that costs one rotation where the body-frame form would rotate the
  // acceleration in and the force out. The rotational part of the moment
  // stays in P, where the inertia matrix is constant.
  const vec3 eta = {chi[6], chi[7], chi[8]};
  const vec3 a_B = p.name(m.vd - gravity);
  const vec3 c_B = p.name(mul(m.R, eta));
  wrench out;
  out.f = p.name(chi[9] * a_B + cross(m.wd, c_B) + cross(m.w, p.name(cross(m.w, c_B))) - vec3{ext[0], ext[1], ext[2]});
  const vec3 w_P = p.name(mul_t(m.R, m.w));
  const vec3 wd_P = p.name(mul_t(m.R, m.wd));
  const vec3 n_P = p.name(inertia_times(chi, wd_P) + cross(w_P, p.name(inertia_times(chi, w_P))));
  out.n = p.name(mul(m.R, n_P) + cross(c_B, a_B) - vec3{ext[3], ext[4], ext[5]});
  return out;
}

}  // namespace pkmdyn::gen
