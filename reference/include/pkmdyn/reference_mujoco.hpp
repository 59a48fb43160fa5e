// Independent numeric reference for the inverse dynamics: a MuJoCo model of the
// open tree (legs as hinge/slide chains on the KK frames, platform as a free
// body), closed by solving M qacc + c - Q_ext = S^T lambda + J_c^T mu.
// It shares nothing with what it checks but the numeric description and the
// trajectory (pkmdyn::common): the leg joint values come from Newton's method on
// MuJoCo's own site positions, the leg rates and accelerations from MuJoCo's
// site Jacobians and accelerations, everything dynamic from MuJoCo, the loop
// Jacobian from mj_jac at the spherical-joint centres.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pkmdyn/description.hpp"
#include "pkmdyn/state.hpp"

struct mjModel_;
struct mjData_;

namespace pkmdyn::reference {

// A configuration in which every leg tip sits on its platform vertex: the
// model is emitted in this pose, so MuJoCo's `connect` anchors (derived from
// qpos0 at compile time) describe the real loops.
struct assembled_pose {
  std::vector<std::array<double, 3>> q;  // per leg, KK order (rad or m)
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};  // B_R_P, row-major
  std::array<double, 3> p{};                          // origin of P in B
};

// Leg joint values for the platform pose [px py pz phi1 phi2 phi3] (ZYX Euler),
// found by Newton's method on the tip sites of the open MuJoCo model from a grid
// of starts, within the joint ranges and on the assembly branch that
// general-legs.md fixes for the leg's type (branch_rules.hpp). nullopt when
// some leg cannot reach its vertex so.
std::optional<assembled_pose> assemble(const mechanism_description& mech,
                                       const std::array<double, 6>& pose);

// The MJCF text of the mechanism. Bodies "leg<i>_link<j>" (i, j from 1) with
// joints "leg<i>_joint<j>" (hinge or slide along the body z axis, body frame =
// KK frame j for every joint value), body "platform" with free joint
// "platform_free", sites "leg<i>_tip" (the leg's `tip` in frame 3) and
// "vertex<i>". A massless body (a universal joint's cross) is not written: its
// joint goes into the next body, placed and oriented there as it is at the pose
// (MuJoCo applies a body's joints in order, so this is the same chain exactly);
// the last body of a leg must have a mass (MuJoCo needs one on a moving leaf).
// With a pose, the bodies are placed in it (hinge/slide `ref` = its joint
// values) and one `connect` equality per leg ("loop<i>", body1 = platform,
// anchor = vertex) closes the loops; without one, the joint zero pose is used and no `connect` is written.
std::string build_mjcf(const mechanism_description& mech,
                       const std::optional<assembled_pose>& pose = std::nullopt);

struct energy_parts {
  double potential = 0.0;  // gravity, J (MuJoCo: -sum m g . com)
  double kinetic = 0.0;    // J, qvel^T M qvel / 2
};

class mujoco_reference {
 public:
  // Builds and compiles the MJCF once, assembled at mech.home when it is set
  // and reachable. Throws pkmdyn::input_error outside the supported class and
  // std::runtime_error with MuJoCo's message when compilation fails.
  explicit mujoco_reference(const mechanism_description& mech);
  mujoco_reference(const mechanism_description& mech, const std::optional<assembled_pose>& pose);
  ~mujoco_reference();
  mujoco_reference(const mujoco_reference&) = delete;
  mujoco_reference& operator=(const mujoco_reference&) = delete;

  // The full state for a platform state, from this model alone: each leg's
  // joint values by Newton's method on its tip site (seeded with the last
  // solution and the assembled pose, then a grid; within the joint ranges and
  // on the leg's branch), its rates from the site Jacobians (J_tip qd = velocity
  // of the vertex site) and its accelerations from MuJoCo's site accelerations
  // (J_tip qdd = acceleration of the vertex - tip acceleration at qdd = 0).
  // Throws pkmdyn::kinematics_error: unreachable (no solution on the branch),
  // leg_singular (the tip Jacobian's sigma_min / sigma_max below 1e-10).
  mechanism_state complete_state(const platform_state& ps, const std::array<double, 6>& wrench = {});

  // inverse_dynamics(complete_state(ps, wrench)): the torques from the platform
  // state alone, blind to whatever leg state the code under test computed.
  Eigen::Matrix<double, 6, 1> inverse_dynamics(const platform_state& ps, const std::array<double, 6>& wrench = {});

  // Virtual joint forces on the active joints (legs in order, active joints in
  // KK order), given the full tree state: every leg joint's q, qd, qdd and the
  // platform pose, twist, acceleration and external wrench (in B). The state
  // must be consistent (loops closed at position, velocity and acceleration
  // level); no finite differences inside. Throws pkmdyn::kinematics_error
  // (parallel_singular) when [S^T J_c^T] is rank deficient.
  Eigen::Matrix<double, 6, 1> inverse_dynamics(const mechanism_state& s);

  // Loop multipliers of the last inverse_dynamics call, 3 per leg: the force (N,
  // in B) the platform exerts on leg i's tip (the platform receives minus it).
  const Eigen::VectorXd& multipliers() const { return mu_; }
  // |A x - f| / |f| of the last solve (A = [S^T J_c^T]).
  double residual() const { return residual_; }

  // Total kinetic + gravitational potential energy of all bodies (J), from
  // MuJoCo's mj_energyPos / mj_energyVel; and the two parts.
  double energy(const mechanism_state& s);
  energy_parts energies(const mechanism_state& s);

  const std::string& mjcf() const { return mjcf_; }
  bool has_loop_constraints() const { return assembled_; }

  // Low-level access, for checks: writes qpos, qvel, qacc from the state and
  // runs MuJoCo's position and velocity stages.
  void set_state(const mechanism_state& s);
  const mjModel_* model() const { return model_; }
  mjData_* data() { return data_; }
  // The MuJoCo body that carries the joint (the next massive one when the
  // joint's own body is massless).
  int body_id(std::size_t leg, std::size_t joint) const { return leg_body_[leg][joint]; }
  int tip_site(std::size_t leg) const { return tip_site_[leg]; }
  int vertex_site(std::size_t leg) const { return vertex_site_[leg]; }
  int platform_body_id() const { return platform_body_; }
  int dof(std::size_t leg, std::size_t joint) const { return leg_dof_[leg][joint]; }
  int platform_dof() const { return platform_dof_; }  // first of 6: v (B), then omega (P)

 private:
  void compile(const std::optional<assembled_pose>& pose);
  void set_platform(const platform_state& ps);
  bool newton_leg(std::size_t leg, const Eigen::Vector3d& target, std::array<double, 3>& q);
  bool acceptable(std::size_t leg, const Eigen::Vector3d& target, std::array<double, 3>& q);
  std::optional<std::array<double, 3>> solve_leg(std::size_t leg, const Eigen::Vector3d& target);
  Eigen::Matrix3d tip_jacobian(std::size_t leg);

  friend std::optional<assembled_pose> assemble(const mechanism_description&, const std::array<double, 6>&);

  mechanism_description mech_;
  std::string mjcf_;
  bool assembled_ = false;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<std::array<int, 3>> leg_body_, leg_qpos_, leg_dof_;
  std::vector<int> tip_site_, vertex_site_;
  std::vector<std::array<double, 3>> seed_;  // the assembled pose's joint values
  std::vector<std::optional<std::array<double, 3>>> last_;  // complete_state's last solution
  int platform_body_ = -1, platform_qpos_ = -1, platform_dof_ = -1;
  Eigen::VectorXd mu_;
  double residual_ = 0.0;
};

}  // namespace pkmdyn::reference
