// pkmdyn identify: dynamic identification of the base inertial parameters from
// measured motor torques, by weighted least squares on the stacked base
// regressor (the math is in identify.cpp).
#include <iostream>

#include "cli_common.hpp"
#include "identify.hpp"

namespace pkmdyn::cli {

namespace {
struct identify_options {
  std::string config, trajectory, paper, data, out;
  bool motor_model = false;
  double weak = 1e-2;
  std::string plot;
};
}  // namespace

void add_identify(CLI::App& app) {
  auto opt = std::make_shared<identify_options>();
  auto* cmd = app.add_subcommand("identify", "identify the base inertial parameters from measured motor torques");
  cmd->add_option("--data", opt->data, "samples in the `pkmdyn torques` CSV layout (measured tau)")->required();
  cmd->add_option("--trajectory", opt->trajectory, "the trajectory the data follow (YAML)");
  cmd->add_option("--paper", opt->paper, "the data follow a trajectory of the paper: A or B");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--out", opt->out, "write the estimates to this YAML file");
  cmd->add_flag("--motor-model", opt->motor_model,
                "append rotor inertia, viscous and Coulomb friction of every motor to the regressor");
  cmd->add_option("--weak", opt->weak, "report directions whose singular value is below this times the largest")
      ->capture_default_str();
  cmd->add_option("--plot", opt->plot, "PNG plot: each estimate over its config value, with 3-sigma error bars");
  cmd->callback([opt] {
    const mechanism_description m = load_config(opt->config.empty() ? default_config() : opt->config);
    const trajectory_description tr = load_motion(opt->trajectory, opt->paper, 0);
    ident::run_options o;
    o.data = opt->data;
    o.out = opt->out;
    o.stack.motor_model = opt->motor_model;
    o.solve.weak_ratio = opt->weak;
    ident::identification_result r;
    const std::string report = ident::run(
        m, tr, o, [](const std::string& path, const std::string& text) { write_atomically(path, text); }, nullptr,
        &r);
    if (!opt->plot.empty()) plot_estimates(r, m.name + ": identified base parameters (" + opt->data + ")", opt->plot);
    std::cout << report;
  });
}

}  // namespace pkmdyn::cli
