// Independent numeric reference for the inverse dynamics: a MuJoCo model of the
// open tree (legs as hinge/slide chains on the KK frames, platform as a free
// body), closed by solving M qacc + c - Q_ext = S^T lambda + J_c^T mu.
// Shares no derivation with the symbolic generator: everything dynamic comes
// from MuJoCo, the loop Jacobian from mj_jac at the spherical-joint centres.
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
// found numerically (Newton from a grid of starts), preferring each leg's elbow
// mode (sign of sin of its second revolute angle) and its joint ranges.
// nullopt when some leg cannot reach its vertex.
std::optional<assembled_pose> assemble(const mechanism_description& mech,
                                       const std::array<double, 6>& pose);

// The MJCF text of the mechanism. Bodies "leg<i>_link<j>" (i, j from 1) with
// joints "leg<i>_joint<j>" (hinge or slide along the body z axis, body frame =
// KK frame j for every joint value), body "platform" with free joint
// "platform_free", sites "leg<i>_tip" and "vertex<i>". With a pose, the bodies
// are placed in it (hinge/slide `ref` = its joint values) and one `connect`
// equality per leg ("loop<i>", body1 = platform, anchor = vertex) closes the
// loops; without one, the joint zero pose is used and no `connect` is written.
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
  int body_id(std::size_t leg, std::size_t joint) const { return leg_body_[leg][joint]; }
  int platform_body_id() const { return platform_body_; }
  int dof(std::size_t leg, std::size_t joint) const { return leg_dof_[leg][joint]; }
  int platform_dof() const { return platform_dof_; }  // first of 6: v (B), then omega (P)

 private:
  void compile(const std::optional<assembled_pose>& pose);

  mechanism_description mech_;
  std::string mjcf_;
  bool assembled_ = false;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<std::array<int, 3>> leg_body_, leg_qpos_, leg_dof_;
  int platform_body_ = -1, platform_qpos_ = -1, platform_dof_ = -1;
  Eigen::VectorXd mu_;
  double residual_ = 0.0;
};

}  // namespace pkmdyn::reference
