// Dynamic identification of the base inertial parameters from measured motor
// torques (interfaces.md section 3, `pkmdyn identify`), independent of how the
// regressor is computed: the generator's interpreter or the compiled
// regressor_base<double> serve alike, so no GiNaC is needed at run time.
//
//  1. stack_regressor: at each sample, the platform rates and accelerations come
//     from the trajectory definition at the sample's t (the sample's pose must
//     equal the trajectory's there to 1e-6), the leg states from
//     runtime::solve_kinematics, and the base regressor D_b (6 x n_base, rows the
//     active joints) from the callable; the motor-torque rows are A^-T D_b per
//     leg (A = the leg's motors matrix). With the optional motor model, per
//     motor: rotor inertia (column thetaddot = A betaddot), viscous friction
//     (thetadot) and Coulomb friction (sign thetadot). A motor-model column that
//     is a combination of the base columns (MEPaM's rotor inertias are: they
//     group into ZZR1 and ZZR2) is left out and reported.
//  2. solve: weighted least squares after Gautier: an unweighted fit gives the
//     noise level sigma_j of each motor from its residuals; rows are weighted by
//     1/sigma_j; the covariance of the estimate is sigma_w^2 (W^T W)^-1. Everything
//     goes through the SVD of the column-scaled weighted regressor, which also
//     gives its condition number and the directions the data barely excite.
//     Data that excite too little (rank below half the parameters, or condition
//     number above 1e12: e.g. the platform at rest) are refused.
//  3. format_report / format_yaml.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "pkmdyn/description.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/state.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::ident {

// Writes the base regressor D (6 x n_base, row-major, rows the active joints
// legs in order, lambda = D chi_base) at a mechanism state (joint values,
// rates, accelerations; platform pose, twist, acceleration in B; zero wrench).
// Returns the generated code's status (0 ok; docs/conventions.md).
using regressor_function = std::function<int(const mechanism_state& state, double* D)>;

// A base regressor with its parameters' names and config values (K chi).
struct regressor_model {
  regressor_function evaluate;
  std::vector<std::string> names;
  std::vector<double> values;
};

// The identification model y = W x stacked over the samples.
struct linear_system {
  Eigen::MatrixXd W;                 // rows: sample-major, one per motor
  Eigen::VectorXd y;                 // measured motor torques
  std::vector<int> motor_of_row;     // motor index of each row
  std::vector<std::string> motors;   // motor names
  std::vector<std::string> names;    // parameter (column) names
  std::vector<double> config_values; // values in the config (NaN where none: motor model)
  std::vector<std::string> notes;    // columns left out and why
  std::size_t samples = 0;
  std::size_t base_count = 0;        // first base_count columns are the base parameters
};

struct stack_options {
  bool motor_model = false;
  double pose_tolerance = 1e-6;      // |pose in file - trajectory's| per coordinate (m, rad)
  double joint_tolerance = 1e-6;     // |joint values in file - IGM's| (rad, m; revolute mod 2 pi)
};

// Evaluates the regressor at every sample. Throws input_error when a sample's
// pose or joint values disagree with the trajectory / the config's inverse
// geometry, or when there are fewer equations than parameters; kinematics_error
// (prefixed with file:line and t) when a sample is unreachable or singular.
linear_system stack_regressor(const mechanism_description& m, const regressor_model& model,
                              const trajectory_description& tr, const io::sample_table& data,
                              const stack_options& options = {});

struct parameter_estimate {
  std::string name;
  double estimate = 0.0;
  double std_dev = 0.0;
  double relative_std = 0.0;   // std_dev / |estimate| (fraction; +inf for a zero estimate)
  double config_value = 0.0;   // NaN when the config has none
  double relative_difference = 0.0;  // (estimate - config) / |config| (NaN when no config value)
  bool poorly_excited = false;       // relative_std above solve_options::poor_relative_std
};

// The directions with sigma_i < weak_ratio sigma_max span a subspace; it is
// reported in a basis of relations, one per pivot parameter (chosen by a
// column-pivoted QR), each 0 on the other pivots.
struct weak_direction {
  double singular_ratio = 0.0;  // ||W_s b|| / sigma_max for the unit direction b in column-scaled coordinates
  // The direction in parameter space (unscaled), normalised so its pivot term
  // (listed first) is 1: moving the estimates along it barely changes the
  // torques. Further terms in decreasing column-scaled weight.
  std::vector<std::pair<std::string, double>> terms;
  double std_along = 0.0;       // standard deviation of the estimate along it, in the pivot parameter's unit
};

struct identification_result {
  std::vector<parameter_estimate> parameters;
  std::vector<weak_direction> weak_directions;
  std::vector<std::string> motors;
  std::vector<double> motor_sigma;    // noise level per motor from the unweighted fit (N m / N)
  std::vector<double> singular_values;  // of the column-scaled weighted regressor, descending
  double condition_number = 0.0;
  int rank = 0;
  double residual_norm = 0.0;         // ||y - W x|| (unweighted)
  double relative_residual = 0.0;     // ||y - W x|| / ||y||
  double weighted_sigma = 0.0;        // sqrt(||W_w (y - W x)||^2 / (rows - columns))
  std::size_t samples = 0, equations = 0;
  std::vector<std::string> notes;
};

struct solve_options {
  double poor_relative_std = 0.10;    // relative std above this: poorly excited
  double weak_ratio = 1e-2;           // sigma_i / sigma_max below this: a weak direction
  double rank_tolerance = 1e-10;      // numeric rank: sigma_i > this * sigma_max
  double max_condition = 1e12;        // above this (or rank < n/2): refused
  int terms_per_direction = 8;        // at most this many terms printed per direction
  double term_threshold = 0.05;       // terms whose scaled weight is below this x the largest are left out
};

// Weighted least squares (Gautier). Throws input_error when the data excite too
// little or the torques are all zero; `source` names the data in messages.
identification_result solve(const linear_system& sys, const solve_options& options = {},
                            const std::string& source = "data");

std::string format_report(const identification_result& r, const std::string& mechanism, const std::string& source,
                          const solve_options& options = {});
std::string format_yaml(const identification_result& r, const std::string& mechanism, const std::string& source);

}  // namespace pkmdyn::ident
