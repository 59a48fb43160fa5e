// What every subcommand shares: the default config, loading, atomic output.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "identify.hpp"
#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::cli {

// The project's configs/mepam.yaml, or the installed copy.
std::string default_config();
mechanism_description load_config(const std::string& path);

// --trajectory F or --paper A|B, with an optional --samples override.
trajectory_description load_motion(const std::string& trajectory_file, const std::string& paper, int samples);

// A number with 17 significant digits, as every CSV and report prints it.
std::string number_text(double v);

// Writes text to path through a temporary file and a rename.
void write_atomically(const std::string& path, const std::string& text);

// The base-parameter placement of the grouping rules, for the *_base models.
gen::base_placement base_placement_for(const mechanism_description& m);

// Draws columns of a CSV against its first column with gnuplot into a PNG.
void plot_csv(const std::string& csv_text, const std::vector<int>& columns, const std::vector<std::string>& titles,
              const std::string& ylabel, const std::string& title, const std::string& png);
// Several panels stacked in one PNG, each its columns (0-based) times `scale`.
struct plot_panel {
  std::vector<int> columns;
  std::vector<std::string> titles;
  std::string ylabel;
  double scale = 1.0;
};
void plot_panels(const std::string& csv_text, const std::vector<plot_panel>& panels, const std::string& title,
                 const std::string& png);

// Identified parameters over their config values with 3-sigma error bars
// (parameters whose config value is zero or missing are left out and named in
// the title); poorly excited ones in a second colour.
void plot_estimates(const ident::identification_result& r, const std::string& title, const std::string& png);

// Motor torques tau = A^-T lambda, leg by leg with each leg's motors matrix.
std::vector<double> motor_torques(const mechanism_description& m, const std::vector<double>& lambda);

// What a generated function's nonzero status means.
const char* status_text(int status);

// A derived function evaluated by the generator's interpreter, its input
// arrays filled by name.
class interpreted_function {
 public:
  explicit interpreted_function(gen::model_function f);
  // Copies n = the input's size values into the input `name` (ignored when the
  // function has no such input).
  void set(const std::string& name, const double* values);
  // Evaluates; a nonzero status throws kinematics_error naming `where` and it.
  const std::vector<std::vector<double>>& run(const std::string& where);
  // The output `name` of the last run.
  const std::vector<double>& output(const std::string& name) const;

 private:
  gen::model_function f_;
  std::vector<std::vector<double>> in_, out_;
};

void add_generate(CLI::App& app);
void add_report(CLI::App& app);
void add_torques(CLI::App& app);
void add_baseparams(CLI::App& app);
void add_kinematics(CLI::App& app);
void add_identify(CLI::App& app);
void add_export_mjcf(CLI::App& app);
void add_simulate(CLI::App& app);

}  // namespace pkmdyn::cli
