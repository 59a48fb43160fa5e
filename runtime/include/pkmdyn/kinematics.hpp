// Numeric kinematics of a parallel mechanism of the supported class (legs of
// three KK joints ending at a spherical joint on the platform), Eigen only.
// It is the runtime's own path from a platform state to leg joint states, and
// the oracle the generated code and the numeric reference are checked against.
//
// Conventions (mepam-model.md sections 1-3):
// - B is the base frame; every vector returned here is expressed in B unless said
//   otherwise. Lengths in m, angles in rad, time in s.
// - Joint j of a leg carries frame j; T(j-1, j) = Rz(gamma) Tz(b) Rx(alpha) Tx(d)
//   Rz(theta) Tz(r), with frame 0 = B. Its axis is z_j through the origin of frame j.
// - A leg's joint vector q (Vector3d) is in KK order (base outward): theta (rad) for
//   a revolute joint, r (m) for a prismatic one. Its vertex (the spherical joint
//   centre) is the origin of frame 3 and must equal p + R b_i (loop closure).
// - R = B_R_P (platform orientation), p = origin of P in B (m), b_i = vertex i in P
//   (m). Platform twist t_P = [v; omega] (m/s; rad/s), in B, v of P's origin.
// - Errors: pkmdyn::kinematics_error with .kind and .leg (0-based; -1 for the whole
//   mechanism); the message names the leg 1-based. Misuse (bad leg index, leg
//   without three joints, vertex count != leg count) is std::invalid_argument.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::runtime {

// --- small conversions -------------------------------------------------------

// 3x3 matrix from 9 numbers row-major (platform_state::R).
Eigen::Matrix3d rotation_matrix(const std::array<double, 9>& row_major);
// The 9 numbers row-major of a 3x3 matrix.
std::array<double, 9> row_major(const Eigen::Matrix3d& m);
Eigen::Vector3d to_vector(const std::array<double, 3>& a);
std::array<double, 3> to_array(const Eigen::Vector3d& v);
// hat(a) b = a x b.
Eigen::Matrix3d hat(const Eigen::Vector3d& a);

// --- serial legs --------------------------------------------------------------

// KK transform T(j-1, j) of joint j for the joint-variable value q (theta in rad
// for a revolute joint, r in m for a prismatic one); the other of theta / r is the
// joint's constant. Angles that are exact multiples of pi/2 give exact 0/1 sin/cos.
Eigen::Isometry3d kk_transform(const joint_description& j, double q);

// B_T_j for j = 1, 2, 3 of leg `leg` (0-based) at joint values q (KK order).
std::array<Eigen::Isometry3d, 3> leg_frames(const mechanism_description& m, int leg,
                                            const Eigen::Vector3d& q);

// Vertex of leg `leg` (origin of its frame 3), in B, m.
Eigen::Vector3d leg_vertex(const mechanism_description& m, int leg, const Eigen::Vector3d& q);

// True for legs of a known type (pkmdyn/legs/leg_type.hpp), which have a
// closed-form inverse geometry. Other legs (built in code; the loader refuses
// them) are solved by Newton iterations.
bool has_closed_form(const leg_description& leg);

// Joint values of one leg whose vertex is at `vertex` (in B, m), without the range
// and singularity checks of inverse_geometry. Closed form for has_closed_form legs
// (the leg type's branch rule; revolute values wrapped to [-pi, pi]);
// otherwise damped Newton iterations on vertex(q) - vertex = 0 from `seed` (zeros if
// null). Throws kinematics_error: unreachable (|cos beta_b| > 1 beyond 1e-12,
// never NaN) or no_convergence (Newton).
Eigen::Vector3d leg_inverse_geometry(const mechanism_description& m, int leg,
                                     const Eigen::Vector3d& vertex,
                                     const Eigen::Vector3d* seed = nullptr);
// The Newton path alone, for any leg structure (tests use it on MEPaM legs too).
Eigen::Vector3d leg_inverse_geometry_newton(const mechanism_description& m, int leg,
                                            const Eigen::Vector3d& vertex,
                                            const Eigen::Vector3d& seed);

// J_3i (3x3): v_vertex (in B, m/s) = J_3i qdot_i. Column k: z_k x (p_vertex - p_k)
// for a revolute joint (m/rad), z_k for a prismatic one (unitless), in B.
Eigen::Matrix3d leg_jacobian(const mechanism_description& m, int leg, const Eigen::Vector3d& q);

// (dJ_3i/dt) qdot_i (m/s^2, in B): the vertex acceleration when the joint
// accelerations are zero, so a_vertex = J_3i qddot_i + leg_bias_acceleration.
Eigen::Vector3d leg_bias_acceleration(const mechanism_description& m, int leg,
                                      const Eigen::Vector3d& q, const Eigen::Vector3d& qd);

// sigma_min / sigma_max of J_3i (0 for a singular leg); below
// limits.leg_condition the leg is singular.
double leg_sigma_ratio(const mechanism_description& m, int leg, const Eigen::Vector3d& q);

// --- the closed loop ------------------------------------------------------------

// J_ti (3x6) = [1, -hat(R b_i)]: v_vertex_i = J_ti t_P, t_P = [v; omega] in B.
// R = B_R_P, b_i = vertex in P (m).
Eigen::Matrix<double, 3, 6> platform_jacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& b_i);

// J_M^-1 (6x6): qdot_A = J_M^-1 t_P. Rows: the active rows of J_3i^-1 J_ti, leg by
// leg, active joints in KK order (MEPaM: beta_1a, beta_1b, beta_2a, ...). q: joint
// values of every leg (from inverse_geometry) at orientation R. Requires six active
// joints in all and nonsingular legs (no check here).
Eigen::Matrix<double, 6, 6> inverse_manipulator_jacobian(const mechanism_description& m,
                                                         const Eigen::Matrix3d& R,
                                                         const std::vector<Eigen::Vector3d>& q);

// cond(J_M^-1 with its angular columns (3..5) divided by m.length_scale()), i.e. the
// map from [v; length_scale * omega], which makes the matrix dimensionally
// homogeneous. +infinity when J_M^-1 is rank deficient. Above
// limits.parallel_condition the mechanism is parallel singular.
double parallel_condition_number(const mechanism_description& m, const Eigen::Matrix<double, 6, 6>& jm_inv);

// Inverse geometry: joint values of every leg (KK order) for the platform pose
// R = B_R_P, p (m, in B). `seed` (empty, or one per leg) seeds the Newton legs.
// Throws kinematics_error, checked leg by leg in order (unreachable or
// no_convergence, then out_of_range, then leg_singular), then parallel_singular
// (leg = -1). A revolute value outside its range is first tried 2 pi higher/lower.
std::vector<Eigen::Vector3d> inverse_geometry(const mechanism_description& m, const Eigen::Matrix3d& R,
                                              const Eigen::Vector3d& p,
                                              const std::vector<Eigen::Vector3d>& seed = {});
// The same without the parallel-singularity check (the one that costs an SVD),
// for iterations that check the pose they end on.
std::vector<Eigen::Vector3d> legs_inverse_geometry(const mechanism_description& m, const Eigen::Matrix3d& R,
                                                   const Eigen::Vector3d& p,
                                                   const std::vector<Eigen::Vector3d>& seed = {});
// Same, pose taken from a platform state.
std::vector<Eigen::Vector3d> inverse_geometry(const mechanism_description& m, const platform_state& s,
                                              const std::vector<Eigen::Vector3d>& seed = {});

// Full kinematics: leg joint positions (IGM, all checks above), rates
// qdot_i = J_3i^-1 (v + omega x rho_i) and accelerations from
// J_3i qddot_i = a_vertex_i - (dJ_3i/dt) qdot_i, a_vertex_i = vdot + omegadot x rho_i
// + omega x (omega x rho_i), rho_i = R b_i. The platform state (everything in B) is
// copied into the result; the external wrench is zero.
mechanism_state solve_kinematics(const mechanism_description& m, const platform_state& s,
                                 const std::vector<Eigen::Vector3d>& seed = {});

// How far a pose is from the checks' limits (pose only; twist unused).
// reach_margin, branch_margin: min over legs of a known type of that type's
// margins (pkmdyn/legs/: 2R-P 1 - |cos beta_b| and |sin beta_b|);
// min_leg_sigma_ratio: min over legs of sigma_min / sigma_max of J_3i;
// jm_condition: cond of the scaled J_M^-1 (parallel_condition_number).
// Quantities with no leg to take the minimum over are +infinity. Ranges are not
// checked. Throws kinematics_error only when some leg is unreachable (reach_margin
// alone is then meaningful: it is in the error's message) or does not converge.
struct kinematic_margins {
  double reach_margin;
  double min_leg_sigma_ratio;
  double branch_margin;
  double jm_condition;
};
kinematic_margins margins(const mechanism_description& m, const platform_state& s,
                          const std::vector<Eigen::Vector3d>& seed = {});

// Leg joint rates and accelerations by central finite differences (8th order, step
// h in s) of the inverse geometry along trajectory `tr` at time t; the positions are
// the IGM at t (all checks), the platform state the analytic one of the trajectory.
// Shares nothing with the Jacobians above: an independent check for them. Revolute
// values of the neighbouring samples are unwrapped against the centre's.
mechanism_state finite_difference_state(const mechanism_description& m, const trajectory_description& tr,
                                        double t, double h = 1e-3,
                                        const std::vector<Eigen::Vector3d>& seed = {});

}  // namespace pkmdyn::runtime
