// pkmdyn as a library: what the CLI (tools/pkmdyn) and the Python module
// (python/) both call. Load a mechanism, derive a model from a typed function
// description, evaluate it interpreted (one state or arrays of states; compiled
// code through pkmdyn/api/compiled_function.hpp), along a trajectory, generate
// code, identify, simulate.
//
// Frames and units throughout (docs/conventions.md): B is the base frame, P the
// platform frame; lengths in m, angles in rad, time in s, forces in N, moments
// in N m. Inputs that are wrong raise pkmdyn::input_error naming what and
// where; a state the mechanism cannot take raises pkmdyn::kinematics_error
// naming t, the leg where there is one, and the reason.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pkmdyn/api/evaluator.hpp"
#include "pkmdyn/description.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/identification/identify.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/status.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::api {

using gen::emission_mode;
using gen::function_spec;

// A base inertial parameter: its grouping expression in the standard ones and
// its value for the config (unit of the parameter: kg m^2, kg m or kg).
struct base_parameter {
  std::string name, expression, rule;
  double value = 0.0;
};

// A mechanism loaded and validated, with what derivations share (the
// reference values at the home pose, the base-parameter grouping) computed on
// first use. Copies share those.
class mechanism {
 public:
  // Loads a YAML config (interfaces.md section 1); input_error "file:line: key: reason".
  static mechanism load(const std::string& path);
  explicit mechanism(mechanism_description d);

  const mechanism_description& description() const;
  // The config's `name`, as written.
  const std::string& name() const;
  // The C++ identifier the generated code uses for it (namespace, file names).
  std::string identifier() const;
  // Base parameters in the order of `pkmdyn baseparams`; input_error when the
  // grouping rules do not apply to this mechanism.
  std::vector<base_parameter> base_parameters() const;
  // The placement the *_base models take (throws like base_parameters).
  const gen::base_placement& base_placement() const;
  const gen::reference_values& reference() const;

 private:
  struct shared;
  std::shared_ptr<shared> s_;
};

// interfaces.md section 2; input_error "file:line: key: reason".
trajectory_description load_trajectory(const std::string& path);
// One of --trajectory FILE and --paper A|B (exactly one non-empty), with
// `samples` (0: the trajectory's own; else at least 2) overriding the count.
trajectory_description motion(const std::string& trajectory_file, const std::string& paper, int samples = 0);

// A derived function (a straight-line program) and its interpreter; its
// arguments, checks and evaluate/evaluate_rows are api::evaluator's.
class model final : public evaluator {
 public:
  explicit model(gen::model_function f);
  // Operation counts of the emitted code (interfaces.md section 4 counting rules).
  long mul() const, div() const, add() const;
  std::map<std::string, long> calls() const;
  const gen::model_function& function() const { return f_; }

 private:
  int run(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const override;
  void run_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                int* status) const override;

  gen::model_function f_;
};

// Derives one function (mode `inertia` unless the spec says otherwise).
model derive(const mechanism& m, const function_spec& spec);

// The inputs of the idm_* and regressor_* functions at a mechanism state, by
// input name (q, qd, qdd, R, p, v, omega, vdot, omegadot, wrench); `chi`
// (inertial parameters) is given to an input `chi` or `chi_base` when f takes
// one. f: interpreted or compiled.
std::vector<std::vector<double>> state_inputs(const evaluator& f, const mechanism_state& st,
                                              const std::vector<double>& chi = {});

// `pkmdyn torques`: joint values, lambda and tau along a trajectory (the
// columns of io::torque_columns). Noise: Gaussian, `noise` times each motor's
// RMS torque, added to tau only (synthetic measurements), seeded by `seed`.
struct torque_options {
  std::string method = "ki", params = "full";
  double noise = 0.0;
  unsigned seed = 1;
};
io::table torques(const mechanism& m, const trajectory_description& tr, const torque_options& options = {});
// The same with the given idm_* function f (interpreted or compiled, in any
// mode; output lambda): its spec's parameter set picks the inertial parameters
// an input chi or chi_base takes (the config's standard ones or K chi).
io::table torques(const mechanism& m, const trajectory_description& tr, const evaluator& f, double noise = 0.0,
                  unsigned seed = 1);

// Motor torques tau = A^-T lambda, leg by leg with each leg's motors matrix.
std::vector<double> motor_torques(const mechanism_description& m, const std::vector<double>& lambda);

// `pkmdyn generate`: every function in every mode with the emitted files.
gen::generation generate(const mechanism& m, const gen::progress_callback& progress = nullptr);

// `pkmdyn baseparams --format json|md` and `pkmdyn report`'s texts.
std::string base_parameters_json(const mechanism& m);
std::string base_parameters_markdown(const mechanism& m);

// A base regressor of m as identification takes it: f evaluates a
// regressor_base (interpreted or compiled, any mode whose inputs are state
// inputs), with the base parameters' names and config values. input_error when
// f's output D is not (active joints) x (base parameters).
ident::regressor_model regressor(const mechanism& m, std::shared_ptr<const evaluator> f);
// The interpreted base regressor of a mechanism (regressor_base, inertia mode).
ident::regressor_model interpreted_regressor(const mechanism& m);
// `pkmdyn identify`: stack the regressor (the given one, else the interpreted
// one) over the samples and solve.
struct identify_options {
  ident::stack_options stack;
  ident::solve_options solve;
};
ident::identification_result identify(const mechanism& m, const trajectory_description& tr,
                                      const io::sample_table& data, const identify_options& options = {},
                                      const ident::regressor_model* regressor = nullptr);

// `pkmdyn simulate`: the direct model integrated by RK4 (runtime/simulation.hpp).
struct simulate_options {
  std::string controller = "none";  // none (feed-forward torques) or computed-torque
  std::string method = "noc";       // derivation of the models: ki or noc
  double kp = 100.0, kd = 20.0;     // computed-torque gains (1/s^2, 1/s)
  double dt = 1e-3, duration = 0.0; // step and simulated time (s; 0: the trajectory's)
  std::array<double, 6> offset{};   // initial pose minus the trajectory's (m, rad)
};
struct simulation {
  io::table table;                  // io::simulation_columns; the last row's status is nonzero when it stopped
  std::optional<kinematics_error> stop;  // why it stopped before the end, when it did
};
simulation simulate(const mechanism& m, const trajectory_description& tr, const simulate_options& options);

// A simulation that stopped before its end (`pkmdyn simulate` exits with 4):
// the samples before the stop were written; what() says after how many, and why.
struct stopped_early : kinematics_error {
  stopped_early(const kinematics_error& e, std::size_t samples)
      : kinematics_error(e.kind, e.leg,
                         "simulation stopped early after " + std::to_string(samples) +
                             " samples (written; the last has status " + std::to_string(io::stop_code(e.kind)) +
                             "): " + e.what()) {}
};

}  // namespace pkmdyn::api
