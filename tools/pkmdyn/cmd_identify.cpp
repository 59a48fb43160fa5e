// pkmdyn identify: the base inertial parameters from measured motor torques
// (api::identify: weighted least squares on the stacked base regressor).
#include <iostream>

#include "cli_common.hpp"

namespace pkmdyn::cli {

namespace {
struct identify_options {
  std::string config, trajectory, paper, data, out, plot;
  api::identify_options o;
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
  cmd->add_flag("--motor-model", opt->o.stack.motor_model,
                "append rotor inertia, viscous and Coulomb friction of every motor to the regressor");
  cmd->add_option("--weak", opt->o.solve.weak_ratio,
                  "report directions whose singular value is below this times the largest")
      ->capture_default_str();
  cmd->add_option("--plot", opt->plot, "PNG plot: each estimate over its config value, with 3-sigma error bars");
  cmd->callback([opt] {
    const api::mechanism m = load_config(opt->config);
    const trajectory_description tr = api::motion(opt->trajectory, opt->paper, 0);
    const io::sample_table data = io::read_samples(opt->data, m.description());
    const ident::identification_result r = api::identify(m, tr, data, opt->o);
    const std::string report = ident::format_report(r, m.name(), opt->data, opt->o.solve);
    if (!opt->out.empty()) write_atomically(opt->out, ident::format_yaml(r, m.name(), opt->data));
    if (!opt->plot.empty()) {
      std::vector<io::estimate_bar> bars;
      for (const auto& p : r.parameters)
        bars.push_back({p.name, p.estimate, p.std_dev, p.config_value, p.poorly_excited});
      io::plot_estimates(bars, m.name() + ": identified base parameters (" + opt->data + ")", opt->plot);
    }
    std::cout << report;
  });
}

}  // namespace pkmdyn::cli
