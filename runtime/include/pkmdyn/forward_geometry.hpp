// Direct geometric model (forward kinematics) of a mechanism of the supported
// class: the platform pose from the six active joint values, by Newton
// iterations on the loop closure, and the platform twist from the active rates.
//
// Conventions are those of kinematics.hpp: everything in B, lengths in m, angles
// in rad; R = B_R_P, p = origin of P in B; t_P = [v; omega] in B; active joint
// values legs in order, active joints in KK order (MEPaM: beta_1a, beta_1b,
// beta_2a, beta_2b, beta_3a, beta_3b).
//
// The direct geometry of a parallel mechanism has several solutions (assembly
// modes of the platform). This returns the one Newton reaches from the seed,
// on each leg's branch of the seed: seed it near (the previous sample of a
// trajectory, a pose known within a few mm and degrees).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"

namespace pkmdyn::runtime {

struct forward_geometry_options {
  // Converged when the residual (below) is at most this: rad for revolute active
  // joints; prismatic residuals (m) are divided by m.length_scale() first.
  double tolerance = 1e-13;
  // Also converged when the full Newton step, max(|dv| / length_scale, |domega|)
  // (rad), is at most this: the pose is then known to rounding even where a
  // nearly singular leg (small |sin beta_b|) amplifies the IGM's rounding and
  // keeps the joint residual above `tolerance` (measured: up to 3e-13).
  double step_tolerance = 1e-13;
  int max_iterations = 50;
  // Largest pose change per iteration, max(|dv| / length_scale, |domega|), in rad:
  // a longer Newton step is shortened to it, so a far seed walks instead of
  // jumping across the workspace.
  double max_step = 0.25;
  // Step halvings tried per iteration when the full step makes the residual grow
  // or reaches a pose the inverse geometry refuses (unreachable, out of range,
  // singular).
  int max_halvings = 30;
};

struct forward_geometry_result {
  Eigen::Matrix3d R;               // B_R_P, orthonormal
  Eigen::Vector3d p;               // origin of P in B, m
  std::vector<Eigen::Vector3d> q;  // every leg's joint values at (R, p), KK order (rad or m)
  // Assembly mode of each leg: its type's branch sign (legs::branch_of; MEPaM:
  // sign of sin beta_ib) for closed-form legs, 0 for the others.
  std::vector<int> elbow;
  int iterations = 0;              // Newton iterations taken (0: the seed was the answer)
  double residual = 0.0;           // final max-abs residual, units of `tolerance`
  double step = 0.0;               // size of the last Newton step computed, units of `max_step`
                                   // (at most step_tolerance when that criterion ended the iterations)
};

// The six active joint values of a mechanism state (legs in order, active joints
// in KK order); q: every leg's joint values (KK order).
Eigen::Matrix<double, 6, 1> active_joints(const mechanism_description& m, const std::vector<Eigen::Vector3d>& q);

// Platform pose for the active joint values q_active (rad or m, order above).
// Seed: the pose (R_seed = B_R_P, p_seed in m) and optionally every leg's joint
// values there (q_seed, KK order): they fix each leg's branch (closed-form legs:
// sign of sin beta_b of q_seed; Newton legs: their seed); empty: the
// description's elbow modes. Residual r = q_active - q_A(IGM(pose)), revolute
// entries wrapped to (-pi, pi]; step t = J_M r solved from J_M^-1 (QR with column
// pivoting); update p += v, R = exp(hat(omega)) R, re-orthonormalised. The
// returned pose passes every check of inverse_geometry.
// Throws kinematics_error: parallel_singular (leg -1) when J_M^-1 at the seed or
// at every trial step of an iteration is singular; no_convergence (leg -1) when
// neither tolerance is met within max_iterations, or no step
// halving reduces it (unreachable targets end here); the message names the
// iteration and the residual. A seed the inverse geometry refuses rethrows its
// error with "forward geometry: seed pose: " in front. Misuse
// (q_seed of the wrong size, not six active joints) is std::invalid_argument.
forward_geometry_result forward_geometry(const mechanism_description& m, const Eigen::Matrix<double, 6, 1>& q_active,
                                         const Eigen::Matrix3d& R_seed, const Eigen::Vector3d& p_seed,
                                         const std::vector<Eigen::Vector3d>& q_seed = {},
                                         const forward_geometry_options& options = {});
// Seeded from a previous solution (its pose and leg joint values): the tracking use.
forward_geometry_result forward_geometry(const mechanism_description& m, const Eigen::Matrix<double, 6, 1>& q_active,
                                         const forward_geometry_result& previous,
                                         const forward_geometry_options& options = {});

// Platform twist t_P = [v (m/s); omega (rad/s)], in B, from the active joint
// rates qd_active (rad/s or m/s, order above): t_P = J_M qd_active, solved from
// J_M^-1 at R (B_R_P) and the legs' joint values q_legs (KK order, from
// inverse_geometry or forward_geometry). Throws kinematics_error
// (parallel_singular, leg -1) when cond(J_M^-1) exceeds limits.parallel_condition.
Eigen::Matrix<double, 6, 1> platform_twist(const mechanism_description& m, const Eigen::Matrix3d& R,
                                           const std::vector<Eigen::Vector3d>& q_legs,
                                           const Eigen::Matrix<double, 6, 1>& qd_active);

}  // namespace pkmdyn::runtime
