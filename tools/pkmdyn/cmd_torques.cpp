// pkmdyn torques: joint and motor torques along a trajectory (api::torques).
#include "cli_common.hpp"

namespace pkmdyn::cli {

namespace {
struct torques_options {
  std::string config, trajectory, paper, out, plot;
  int samples = 0;
  api::torque_options t;
};
}  // namespace

void add_torques(CLI::App& app) {
  auto opt = std::make_shared<torques_options>();
  auto* cmd = app.add_subcommand("torques", "joint and motor torques along a trajectory");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--trajectory", opt->trajectory, "trajectory (YAML, interfaces.md section 2)");
  cmd->add_option("--paper", opt->paper, "a trajectory of the paper: A or B");
  cmd->add_option("--samples", opt->samples, "number of samples (overrides the trajectory's)");
  cmd->add_option("--method", opt->t.method, "ki or noc")->check(CLI::IsMember({"ki", "noc"}))->capture_default_str();
  cmd->add_option("--params", opt->t.params, "full or base")->check(CLI::IsMember({"full", "base"}))->capture_default_str();
  cmd->add_option("--out", opt->out, "output CSV (default: stdout)");
  cmd->add_option("--plot", opt->plot, "PNG plot of the motor torques");
  cmd->add_option("--noise", opt->t.noise,
                  "add Gaussian noise of this fraction of each motor's RMS torque to tau (synthetic measurements)");
  cmd->add_option("--seed", opt->t.seed, "seed of the noise")->capture_default_str();
  cmd->callback([opt] {
    const api::mechanism m = load_config(opt->config);
    const io::table t = api::torques(m, api::motion(opt->trajectory, opt->paper, opt->samples), opt->t);
    const std::string csv = io::csv_text(t);
    if (!opt->plot.empty()) {
      const io::plot_panel tau = io::motor_panel(m.description(), t.columns);
      io::plot_panels(csv, {tau}, m.name() + ": motor torques (" + opt->t.method + ", " + opt->t.params +
                                      " parameters)", opt->plot);
    }
    emit(csv, opt->out);
  });
}

}  // namespace pkmdyn::cli
