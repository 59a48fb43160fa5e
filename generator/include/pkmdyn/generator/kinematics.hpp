// Symbolic kinematics of the legs and the platform (mepam-model.md sections 2–3):
// frames, recursive twists and accelerations, J_3i, J_ti, J_M^-1, the legs'
// closed-form inverse geometry (legs/), and the joint rates and accelerations a platform
// motion imposes.
#pragma once

#include <optional>
#include <vector>

#include "pkmdyn/generator/kk.hpp"
#include "pkmdyn/generator/ldlt.hpp"

namespace pkmdyn::gen {

using joint_values = std::array<ex, 3>;

// Platform motion, every vector in B; R = B_R_P.
struct platform_motion {
  mat3 R;
  vec3 p, v, w, vd, wd;
};

// Frames of one leg for given joint values.
struct leg_frames {
  std::array<kk_transform, 3> local;  // j-1_R_j, origin of j in j-1
  std::array<mat3, 3> B_R;            // B_R_j
  std::array<vec3, 3> r_B;            // origin of frame j in B
};
leg_frames leg_geometry(program& p, const sym_leg& leg, const joint_values& q);

// Twist and acceleration of a body in its own frame: angular w, wd; linear
// velocity v and acceleration vd of the frame origin.
struct body_motion {
  vec3 w, wd, v, vd;
};
// Linear acceleration of the origin of a child frame, at r in the parent's
// frame, in the parent's frame (before any rotation into the child).
vec3 child_origin_acceleration(program& p, const body_motion& parent, const vec3& r);
// Forward recursion from the base (at rest, linear acceleration base_vd in B,
// e.g. -g to fold gravity in) along the leg.
std::array<body_motion, 3> leg_motion(program& p, const sym_leg& leg, const leg_frames& f, const joint_values& qd,
                                      const joint_values& qdd, const vec3& base_vd);

// J_3i in B: v_vertex = J_3i qdot_i; columns z_k x (vertex - r_k) (R) or z_k (P).
mat3 leg_jacobian(program& p, const sym_leg& leg, const leg_frames& f);

// J_3i written in the leg's axis frame A: B turned by the constant rotation
// Rz(gamma) Rx(alpha) of the first joint, so that its axis is z there and the
// columns carry no constants of the leg's placement. J_3i (in B) = B_R_A J.
struct axis_jacobian {
  mat3 B_R_A;  // exact constants
  mat3 J;
};
axis_jacobian leg_jacobian_in_axis_frame(program& p, const sym_leg& leg, const joint_values& q);

// Rows of J_3i^-1 (adjugate over the determinant). Guards the determinant
// against the leg-singular threshold when `threshold` is given.
struct leg_inverse {
  std::array<vec3, 3> rows;  // rows of J_3i^-1, in B
  ex det, inv_det;
};
// `inv_det` reuses 1/det J of the same Jacobian in another frame.
leg_inverse invert_leg_jacobian(program& p, const mat3& J, std::optional<guard_threshold> threshold, int leg,
                                const ex* inv_det = nullptr);

// The same inverse (rows in B, the same determinant), formed from
// leg_jacobian_in_axis_frame, where J_3i has its zeros.
leg_inverse invert_leg_jacobian_in_axis_frame(program& p, const sym_leg& leg, const joint_values& q,
                                              std::optional<guard_threshold> threshold, int leg_index);

// rho_i = B_R_P b_i.
vec3 vertex_offset(program& p, const platform_motion& m, const sym_leg& leg);

// Row r of J_3i^-1 times J_ti = [1, -hat(rho)]: [r, rho x r].
std::array<ex, 6> platform_row(program& p, const vec3& r, const vec3& rho);

// J_M^-1 (6 x 6, row-major): the active rows of J_3i^-1 J_ti, legs in order.
std::vector<ex> inverse_manipulator_jacobian(program& p, const sym_mechanism& m, const std::vector<leg_inverse>& inv,
                                             const std::vector<vec3>& rho);

// Closed-form inverse geometry of a leg of a known type (legs/leg_type.hpp),
// its revolute joints' sines and cosines registered with the program
// (program::set_sin_cos). Guards unreachable and out-of-range poses.
bool has_closed_form_igm(const sym_leg& leg);
joint_values leg_inverse_geometry(program& p, const sym_leg& leg, const vec3& vertex_B, int leg_index);

// Solves with J_M^-1 (B, 6 x 6) through the LDL^T factors of the Gram matrix
// B B^T, symmetric positive definite wherever B is regular: straight-line code
// with no pivot that can vanish inside the workspace. `threshold[k]`: d_k below
// it is a parallel singularity (its home value over parallel_condition^2).
// The Gram matrix is B S^2 B^T with S = diag(1, 1, 1, 1/L, 1/L, 1/L), L the
// length scale: the angular columns balanced against the linear ones, so that
// its condition number is the square of the scaled one of J_M^-1 (the one the
// limits speak of), small enough for float.
struct pivot_order {
  std::array<guard_threshold, 6> threshold{};
  double length_scale = 1.0;
};
struct lu_factors {
  std::vector<ex> B;   // J_M^-1, 36 row-major
  ldlt_factors gram;   // of B S^2 B^T
  ex s2;                        // 1 / L^2, the weight of the angular columns
};
lu_factors lu_factor(program& p, const std::vector<ex>& B, const pivot_order& order, bool guard);
// x with B^T x = y, i.e. J_M^T y.
std::array<ex, 6> lu_solve(program& p, const lu_factors& f, const std::array<ex, 6>& y);
// x with B x = y, i.e. J_M y.
std::array<ex, 6> lu_solve_direct(program& p, const lu_factors& f, const std::array<ex, 6>& y);
std::vector<ex> transpose6(const std::vector<ex>& A);
// Thresholds from the numeric J_M^-1 at the reference pose.
pivot_order choose_pivots(const std::vector<double>& B, double parallel_condition, double length_scale);

}  // namespace pkmdyn::gen

namespace pkmdyn::gen {

// The inputs of an inverse dynamic model: every joint's position, rate and
// acceleration (leg by leg, KK order), the platform motion and the external
// wrench on the platform (force, then moment about P's origin, in B).
struct mechanism_motion {
  std::vector<joint_values> q, qd, qdd;
  platform_motion platform;
  std::array<ex, 6> wrench;
};

// Declares the idm inputs q, qd, qdd (3 per leg), R, p, v, omega, vdot,
// omegadot and wrench, with their time derivatives for program::dt.
// Without `rates`, only the positions q, R and p (for I_M).
mechanism_motion declare_motion_inputs(program& p, std::size_t legs, bool rates = true, bool wrench = true);
// Declares the pipeline inputs: platform pose, then (as `what` says) twist and
// acceleration, then (with a `wrench` to fill) the external wrench. Without
// the acceleration inputs the platform's acceleration is zero.
enum class platform_inputs { pose, pose_twist, pose_twist_acceleration };
platform_motion declare_platform_inputs(program& p, platform_inputs what, std::array<ex, 6>* wrench);
// The external wrench on the platform (force, then moment about P's origin, in B).
std::array<ex, 6> declare_wrench_input(program& p);

// Values fixed at generation time from a numeric evaluation at the reference
// pose: thresholds of the singularity guards, each with the home value it is
// a fraction of (guard_threshold), and the LU pivot order.
struct reference_values {
  // The rounding error of |det J_3i| grows as the leg nears its singularity:
  // a 2R-P leg's closed-form geometry takes sqrt(1 - c^2) of a cosine c near 1 there, so
  // its det carries about 4 eps |home| |home| / |det| (guard_threshold).
  static constexpr double leg_det_amplification = 16.0;
  std::vector<guard_threshold> det_threshold;  // per leg, |det J_3i| below: leg singular
  pivot_order pivots;                          // for the solve with (J_M^-1)^T
  // Pivots of the LDL^T of I_M below these (their home values times 1e-12)
  // mean I_M is singular or indefinite: only nonphysical inertial parameters
  // get there, since the J_M^-1 guards catch the singular poses first.
  std::array<guard_threshold, 6> inertia_threshold{};
  // |det| of the structured solve's 3 x 3 system (jm_transpose.hpp) below this
  // (its home value over parallel_condition): parallel singular. value 0: unguarded.
  guard_threshold wrench_det_threshold;
  // The pose the thresholds were taken at, [px py pz phi1 phi2 phi3] (m, rad):
  // the config's home, or without one the automatic pose (reference_pose.hpp).
  // Empty when there are no thresholds (legs without a closed-form IGM).
  std::optional<std::array<double, 6>> pose;
  bool pose_automatic = false;
};

// Everything the kinematics gives from a platform motion: joint values,
// rates, accelerations, with the guards of the inverse geometry and the
// singularity checks.
struct solved_kinematics {
  mechanism_motion motion;
  std::vector<leg_frames> frames;
  std::vector<leg_inverse> inverse;
  std::vector<vec3> rho;
  std::vector<ex> jm_inverse;  // 36, row-major
};
solved_kinematics solve_kinematics(program& p, const sym_mechanism& m, const platform_motion& x,
                                   const std::array<ex, 6>& wrench, const reference_values& ref);

}  // namespace pkmdyn::gen
