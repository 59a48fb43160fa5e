// Newton–Euler wrenches of the bodies (Eqs. 18–19) and the free-leg inverse
// dynamics by the recursive Newton–Euler algorithm over the KK chain.
#pragma once

#include "pkmdyn/generator/kinematics.hpp"

namespace pkmdyn::gen {

// Force, then moment about the frame origin.
struct wrench {
  vec3 f, n;
};

// w_b = M_b tdot_b + W_b t_b - G_b g_b in the body frame. Gravity is folded
// into the motion: `m.vd` is the origin's acceleration minus g (body frame).
wrench body_wrench(program& p, const chi_vector& chi, const body_motion& m);

// h_i: joint forces of the free leg (cut at its spherical joint) for the leg
// motion (with gravity folded into the base acceleration).
joint_values leg_inverse_dynamics(program& p, const sym_leg& leg, const leg_frames& f,
                                  const std::array<body_motion, 3>& motion, const joint_values& qd,
                                  const joint_values& qdd);

// Inertial minus external wrench of the platform, in B at P's origin: what
// the legs must supply. `ext` is the environment's wrench on the platform.
wrench platform_wrench(program& p, const chi_vector& chi, const platform_motion& m, const vec3& gravity,
                       const std::array<ex, 6>& ext);

}  // namespace pkmdyn::gen
