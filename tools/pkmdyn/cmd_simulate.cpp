// pkmdyn simulate: the direct dynamic model integrated along a trajectory,
// open loop or under computed-torque control (api::simulate). A run that
// leaves the workspace writes the samples up to the stop and exits with 4.
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"

namespace pkmdyn::cli {

namespace {

struct simulate_options {
  std::string config, trajectory, paper, offset, out, plot;
  api::simulate_options s;
};

std::array<double, 6> parse_offset(const std::string& text) {
  std::array<double, 6> o{};
  if (text.empty()) return o;
  std::stringstream in(text);
  std::string cell;
  int k = 0;
  while (std::getline(in, cell, ',')) {
    if (k == 6) throw input_error("--offset: expected 6 comma-separated numbers, got more: '" + text + "'");
    std::size_t used = 0;
    try {
      o[k] = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || cell.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(o[k]))
      throw input_error("--offset: entry " + std::to_string(k + 1) + " '" + cell + "' is not a finite number");
    ++k;
  }
  if (k != 6) throw input_error("--offset: expected 6 comma-separated numbers (dpx,dpy,dpz,dphi1,dphi2,dphi3), got " +
                                std::to_string(k));
  return o;
}

}  // namespace

void add_simulate(CLI::App& app) {
  auto opt = std::make_shared<simulate_options>();
  api::simulate_options& s = opt->s;
  auto* cmd = app.add_subcommand("simulate", "integrate the direct dynamic model along a trajectory (RK4)");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--trajectory", opt->trajectory, "trajectory (YAML, interfaces.md section 2)");
  cmd->add_option("--paper", opt->paper, "a trajectory of the paper: A or B");
  cmd->add_option("--controller", s.controller, "none (feed-forward torques) or computed-torque")
      ->check(CLI::IsMember({"none", "computed-torque"}))
      ->capture_default_str();
  cmd->add_option("--kp", s.kp, "computed-torque position gain (1/s^2)")->capture_default_str();
  cmd->add_option("--kd", s.kd, "computed-torque velocity gain (1/s)")->capture_default_str();
  cmd->add_option("--dt", s.dt, "fixed step (s)")->capture_default_str();
  cmd->add_option("--duration", s.duration, "simulated time (s; default: the trajectory's)");
  cmd->add_option("--method", s.method, "derivation of the models: ki or noc")
      ->check(CLI::IsMember({"ki", "noc"}))
      ->capture_default_str();
  cmd->add_option("--offset", opt->offset,
                  "initial pose minus the trajectory's: dpx,dpy,dpz (m),dphi1,dphi2,dphi3 (rad)");
  cmd->add_option("--out", opt->out, "output CSV (default: stdout)");
  cmd->add_option("--plot", opt->plot, "PNG plot of the tracking error and the motor torques");
  cmd->callback([opt] {
    const api::mechanism m = load_config(opt->config);
    const trajectory_description tr = api::motion(opt->trajectory, opt->paper, 0);
    opt->s.offset = parse_offset(opt->offset);
    const api::simulation r = api::simulate(m, tr, opt->s);
    const std::string csv = io::csv_text(r.table);
    if (!opt->plot.empty()) {
      const auto& c = r.table.columns;
      io::plot_panel pos{{7, 8, 9}, {c[7], c[8], c[9]}, "position error (mm)", 1e3};
      io::plot_panel rot{{10, 11, 12}, {c[10], c[11], c[12]}, "orientation error (mrad)", 1e3};
      const io::plot_panel tau = io::motor_panel(m.description(), c);
      const api::simulate_options& o = opt->s;
      const std::string control = o.controller == "none" ? std::string("feed-forward")
                                                         : "computed torque kp " + number_text(o.kp) + " kd " +
                                                               number_text(o.kd);
      io::plot_panels(csv, {pos, rot, tau},
                      m.name() + ": simulation (" + o.method + ", " + control + ", dt " + number_text(o.dt) + " s)" +
                          (r.stop ? ", stopped early" : ""),
                      opt->plot);
    }
    emit(csv, opt->out);
    if (r.stop) throw api::stopped_early(*r.stop, r.table.rows.size());
  });
}

}  // namespace pkmdyn::cli
