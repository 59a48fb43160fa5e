// Forward simulation of a mechanism from its direct dynamic model, and the
// computed-torque law that tracks a trajectory with its inverse model.
//
// The integrator's state is what a real robot measures: the six active joint
// values and rates (legs in order, active joints in KK order; rad, rad/s for R,
// m, m/s for P). At every evaluation the platform pose comes from the direct
// geometric model (forward_geometry, seeded from the last step's pose) and its
// twist from platform_twist; the models themselves are callables, so the
// generated functions (compiled, or interpreted by the CLI) plug in unchanged.
// Conventions of kinematics.hpp: everything in B; R = B_R_P; t_P = [v; omega].
#pragma once

#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "pkmdyn/description.hpp"
#include "pkmdyn/forward_geometry.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::runtime {

using vector6 = Eigen::Matrix<double, 6, 1>;

struct active_state {
  vector6 q = vector6::Zero();   // active joint values
  vector6 qd = vector6::Zero();  // their rates
};

// The mechanism at an active state: pose (with the legs' joint values and the
// Newton iterations it took) and platform twist [v; omega] in B.
struct resolved_state {
  forward_geometry_result pose;
  vector6 twist = vector6::Zero();
};

// Active joint accelerations (units of qd per s) that active forces lambda
// (N m for R, N for P) produce at a state: the direct dynamic model.
using direct_model = std::function<vector6(const resolved_state& s, const vector6& lambda)>;
// The active forces to apply at time t (s) in state s: open loop or feedback.
using force_law = std::function<vector6(double t, const resolved_state& s)>;
// lambda for a platform acceleration [vdot; omegadot] (B) at a state: the
// inverse dynamic model (a pipeline function evaluated at the state's pose and twist).
using inverse_model = std::function<vector6(const resolved_state& s, const vector6& platform_acceleration)>;

struct simulation_sample {
  double t = 0.0;
  active_state x;
  resolved_state s;
  vector6 lambda = vector6::Zero();  // the force law's value at (t, s)
};

// The active state of a platform pose and twist on the trajectory (inverse
// geometry and J_M^-1), resolved: what a simulation starts from. `seed` as in
// inverse_geometry. Throws kinematics_error like solve_kinematics.
struct initial_state {
  active_state x;
  resolved_state s;
};
initial_state state_of(const mechanism_description& m, const platform_state& ps,
                       const std::vector<Eigen::Vector3d>& seed = {});

// Integrates from (t0, x0) for `steps` fixed steps of dt (s) by the classical
// fourth-order Runge-Kutta method, the force law evaluated at every stage.
// Returns steps + 1 samples (the first at t0). `seed` is the pose of x0 (from
// state_of); every later pose is seeded from the previous step's. Errors of
// the direct geometry or of the models (kinematics_error) are rethrown with
// "t = ... s: " in front; a non-finite acceleration is a kinematics_error too.
std::vector<simulation_sample> simulate(const mechanism_description& m, double t0, const active_state& x0,
                                        const forward_geometry_result& seed, double dt, int steps,
                                        const direct_model& f, const force_law& u);
// The same, each sample appended to `out` as it is made: after a throw, `out`
// holds the samples before the stop (what `pkmdyn simulate` writes then).
void simulate_into(std::vector<simulation_sample>& out, const mechanism_description& m, double t0,
                   const active_state& x0, const forward_geometry_result& seed, double dt, int steps,
                   const direct_model& f, const force_law& u);

// Pose coordinates [px py pz phi1 phi2 phi3] (m, rad; ZYX Euler angles, R =
// Rz(phi1) Ry(phi2) Rx(phi3), as the trajectories define them) of a pose.
// Angles in (-pi, pi], phi2 in [-pi/2, pi/2].
std::array<double, 6> pose_coordinates_of(const Eigen::Matrix3d& R, const Eigen::Vector3d& p);

// Tracking error of a state against the trajectory at t: [p - p_d; log(R R_d^T)]
// (m; rad, the rotation vector in B that takes the desired orientation to the
// actual one).
vector6 pose_error(const trajectory_description& tr, double t, const resolved_state& s);

// Task-space computed torque: lambda = idm(s, tdot_d + kd (t_d - t) - kp e),
// e = pose_error. With a perfect model the error obeys e'' + kd e' + kp e = 0
// (to first order in the orientation error). kp in 1/s^2, kd in 1/s.
force_law computed_torque(const trajectory_description& tr, inverse_model idm, double kp, double kd);

// Open loop: the inverse model's forces along the trajectory's desired motion,
// whatever the state (the feed-forward torques).
force_law feed_forward(const mechanism_description& m, const trajectory_description& tr, inverse_model idm);

}  // namespace pkmdyn::runtime
