// Forward simulation of the MuJoCo reference model (the MJCF of
// reference_mujoco.hpp, loops closed by `connect` equalities), driven by given
// active joint forces. It checks a direct dynamic model, or an inverse one in
// open loop, against MuJoCo's own dynamics.
//
// Conventions: everything in B, SI units; R = B_R_P, p = origin of P;
// lambda: forces on the active joints (legs in order, active joints in KK order;
// N m for R, N for P), applied as generalised forces (qfrc_applied).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pkmdyn/description.hpp"
#include "pkmdyn/state.hpp"

struct mjModel_;
struct mjData_;

namespace pkmdyn::reference {

enum class integrator_kind { euler, rk4 };  // MuJoCo's semi-implicit Euler, or RK4

struct simulation_options {
  // Defaults: the setting tests/reference_simulation_test.cpp chose (trajectory A
  // for 1 s under the generated inverse model: drift 5e-7 m, 5e-5 rad).
  double timestep = 5e-5;                      // s
  integrator_kind integrator = integrator_kind::rk4;
  // Loop constraints (`connect`): MuJoCo's solref (time constant s, damping
  // ratio) and solimp (dmin, dmax, width m, midpoint, power). The time constant
  // must be at least 2 timesteps (MuJoCo clamps it otherwise); dmin = dmax =
  // 0.9999 (MuJoCo's largest impedance) makes the constraints as stiff as it allows.
  std::array<double, 2> solref{1e-4, 1.0};
  std::array<double, 5> solimp{0.9999, 0.9999, 0.001, 0.5, 2.0};
  double solver_tolerance = 1e-12;             // MuJoCo opt.tolerance (Newton solver)
  int solver_iterations = 100;
};

// One recorded instant.
struct simulation_sample {
  double t = 0.0;                                       // s
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();      // B_R_P
  Eigen::Vector3d p = Eigen::Vector3d::Zero();          // m
  double loop_violation = 0.0;  // max over legs of |leg tip - platform vertex|, m
};

// lambda (6) at time t (s).
using force_law = std::function<Eigen::Matrix<double, 6, 1>(double t)>;

class reference_simulation {
 public:
  // Compiles the reference MJCF assembled at `initial` (its leg joint values and
  // platform pose: the `connect` anchors are that configuration's) with the
  // options above, gravity from the description, no contacts, and sets the
  // initial positions and velocities (leg q, qd; platform p, R, v, omega).
  // `initial` must satisfy the loop closure (e.g. runtime::solve_kinematics).
  // Throws pkmdyn::input_error outside the supported class, std::invalid_argument
  // for bad options, std::runtime_error when MuJoCo cannot compile the model.
  reference_simulation(const mechanism_description& mech, const mechanism_state& initial,
                       const simulation_options& options = {});
  ~reference_simulation();
  reference_simulation(const reference_simulation&) = delete;
  reference_simulation& operator=(const reference_simulation&) = delete;

  // Back to the initial state, t = 0.
  void reset();
  // One mj_step with lambda held over it. Throws std::runtime_error when MuJoCo
  // reports a bad qpos/qvel/qacc (it would otherwise reset the state silently).
  void step(const Eigen::Matrix<double, 6, 1>& lambda);
  // Steps until t >= duration (s), lambda = force(t + timestep / 2) held over each
  // step (the midpoint: second order in the timestep), and records the state
  // every `record_every` steps (and at the start and end).
  std::vector<simulation_sample> run(double duration, const force_law& force, int record_every = 100);

  double time() const;
  simulation_sample sample();  // the current state
  // The current state: leg q, qd and platform pose and twist (in B); the
  // accelerations are MuJoCo's last qacc, zero before the first step.
  mechanism_state state();

  const std::string& mjcf() const { return mjcf_; }
  const mjModel_* model() const { return model_; }
  mjData_* data() { return data_; }

 private:
  void set_initial();
  void check_warnings();

  mechanism_description mech_;
  mechanism_state initial_;
  simulation_options options_;
  std::string mjcf_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<std::array<int, 3>> leg_qpos_, leg_dof_;
  std::vector<int> active_dof_;
  std::vector<int> tip_site_, vertex_site_;
  int platform_body_ = -1, platform_qpos_ = -1, platform_dof_ = -1;
};

}  // namespace pkmdyn::reference
