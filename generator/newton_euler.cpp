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

joint_values leg_inverse_dynamics(program& p, const sym_leg& leg, const leg_frames& f,
                                  const std::array<body_motion, 3>& motion) {
  joint_values h;
  vec3 F = {0, 0, 0}, N = {0, 0, 0};
  for (int j = 2; j >= 0; --j) {
    const wrench w = body_wrench(p, leg.chi[j], motion[j]);
    if (j == 2) {
      F = w.f;
      N = w.n;
    } else {
      // Child's wrench brought into this frame and about this origin.
      const vec3 Fc = p.name(mul(f.local[j + 1].R, F));
      const vec3 Nc = p.name(mul(f.local[j + 1].R, N));
      F = p.name(w.f + Fc);
      N = p.name(w.n + Nc + cross(f.local[j + 1].p, Fc));
    }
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
