// pkmdyn simulate: integrates the direct dynamic model along a trajectory,
// open loop (the inverse model's feed-forward torques) or under task-space
// computed-torque control, for any valid config (the models are interpreted).
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "identify.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/simulation.hpp"

namespace pkmdyn::cli {

namespace {

struct simulate_options {
  std::string config, trajectory, paper, controller = "none", method = "noc", offset, out, plot;
  double kp = 100.0, kd = 20.0, dt = 1e-3, duration = 0.0;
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

std::vector<double> flat(const Eigen::Matrix3d& R) {
  std::vector<double> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.push_back(R(i, j));
  return r;
}

}  // namespace

void add_simulate(CLI::App& app) {
  auto opt = std::make_shared<simulate_options>();
  auto* cmd = app.add_subcommand("simulate", "integrate the direct dynamic model along a trajectory (RK4)");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--trajectory", opt->trajectory, "trajectory (YAML, interfaces.md section 2)");
  cmd->add_option("--paper", opt->paper, "a trajectory of the paper: A or B");
  cmd->add_option("--controller", opt->controller, "none (feed-forward torques) or computed-torque")
      ->check(CLI::IsMember({"none", "computed-torque"}))
      ->capture_default_str();
  cmd->add_option("--kp", opt->kp, "computed-torque position gain (1/s^2)")->capture_default_str();
  cmd->add_option("--kd", opt->kd, "computed-torque velocity gain (1/s)")->capture_default_str();
  cmd->add_option("--dt", opt->dt, "fixed step (s)")->capture_default_str();
  cmd->add_option("--duration", opt->duration, "simulated time (s; default: the trajectory's)");
  cmd->add_option("--method", opt->method, "derivation of the models: ki or noc")
      ->check(CLI::IsMember({"ki", "noc"}))
      ->capture_default_str();
  cmd->add_option("--offset", opt->offset,
                  "initial pose minus the trajectory's: dpx,dpy,dpz (m),dphi1,dphi2,dphi3 (rad)");
  cmd->add_option("--out", opt->out, "output CSV (default: stdout)");
  cmd->add_option("--plot", opt->plot, "PNG plot of the tracking error and the motor torques");
  cmd->callback([opt] {
    const mechanism_description m = load_config(opt->config.empty() ? default_config() : opt->config);
    const trajectory_description tr = load_motion(opt->trajectory, opt->paper, 0);
    const double duration = opt->duration > 0 ? opt->duration : tr.duration;
    if (!(opt->dt > 0) || !std::isfinite(opt->dt) || opt->dt > duration)
      throw input_error("--dt: expected 0 < dt <= duration (" + number_text(duration) + " s), got " +
                        number_text(opt->dt));
    if (opt->duration < 0 || !std::isfinite(opt->duration))
      throw input_error("--duration: expected a positive number of seconds, got " + number_text(opt->duration));
    if (!(opt->kp >= 0) || !(opt->kd >= 0) || !std::isfinite(opt->kp) || !std::isfinite(opt->kd))
      throw input_error("--kp, --kd: expected finite gains >= 0");
    const std::array<double, 6> offset = parse_offset(opt->offset);
    const double steps_real = std::round(duration / opt->dt);
    if (steps_real > 1e7) throw input_error("--dt: " + number_text(steps_real) + " steps; at most 1e7");
    const int steps = static_cast<int>(steps_real);

    const gen::reference_values ref = gen::compute_reference_values(m);
    const std::vector<double> chi = m.standard_parameters();
    const std::array<double, 6> no_wrench{};
    auto ddm = std::make_shared<interpreted_function>(
        gen::build_function(m, "ddm_" + opt->method + "_full", gen::emission_mode::inertia, ref));
    auto idm = std::make_shared<interpreted_function>(
        gen::build_function(m, "pipeline_" + opt->method + "_full", gen::emission_mode::inertia, ref));
    for (auto* f : {ddm.get(), idm.get()}) {
      f->set("chi", chi.data());
      f->set("wrench", no_wrench.data());
    }
    auto set_state = [](interpreted_function& f, const runtime::resolved_state& s) {
      f.set("R", flat(s.pose.R).data());
      f.set("p", s.pose.p.data());
      f.set("v", s.twist.data());
      f.set("omega", s.twist.data() + 3);
    };
    const runtime::direct_model direct = [ddm, set_state](const runtime::resolved_state& s,
                                                          const runtime::vector6& lambda) {
      set_state(*ddm, s);
      ddm->set("lambda", lambda.data());
      ddm->run("direct model");
      return runtime::vector6(Eigen::Map<const runtime::vector6>(ddm->output("qdd").data()));
    };
    const runtime::inverse_model inverse = [idm, set_state](const runtime::resolved_state& s,
                                                            const runtime::vector6& tdot) {
      set_state(*idm, s);
      idm->set("vdot", tdot.data());
      idm->set("omegadot", tdot.data() + 3);
      idm->run("inverse model");
      return runtime::vector6(Eigen::Map<const runtime::vector6>(idm->output("lambda").data()));
    };
    const runtime::force_law law = opt->controller == "computed-torque"
                                       ? runtime::computed_torque(tr, inverse, opt->kp, opt->kd)
                                       : runtime::feed_forward(m, tr, inverse);

    pose_coordinates c0 = evaluate_coordinates(tr, 0.0);
    for (int k = 0; k < 6; ++k) c0.x[k] += offset[k];
    runtime::initial_state x0;
    try {
      x0 = runtime::state_of(m, platform_state_from_coordinates(c0));
    } catch (const kinematics_error& e) {
      throw kinematics_error(e.kind, e.leg, "initial pose (t = 0 s, with --offset): " + std::string(e.what()));
    }
    const auto samples = runtime::simulate(m, 0.0, x0.x, x0.s.pose, opt->dt, steps, direct, law);

    // Columns: time, pose, its error, active joints, lambda, tau, Newton iterations.
    const auto all = ident::torque_csv_columns(m);
    std::vector<std::string> columns = {"t", "px", "py", "pz", "phi1", "phi2", "phi3",
                                        "e_px", "e_py", "e_pz", "e_rx", "e_ry", "e_rz"};
    std::size_t joint = 7;
    for (const auto& leg : m.legs)
      for (const auto& j : leg.joints) {
        if (j.active) columns.push_back(all[joint]);
        ++joint;
      }
    for (const auto& n : all)
      if (n.rfind("lambda", 0) == 0 || n.rfind("tau", 0) == 0) columns.push_back(n);
    columns.push_back("dgm_iterations");
    std::string csv;
    for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + columns[k];
    csv += "\n";
    for (const auto& s : samples) {
      const std::array<double, 6> x = runtime::pose_coordinates_of(s.s.pose.R, s.s.pose.p);
      const runtime::vector6 e = runtime::pose_error(tr, s.t, s.s);
      const std::vector<double> lambda(s.lambda.data(), s.lambda.data() + 6);
      const std::vector<double> tau = motor_torques(m, lambda);
      std::vector<double> row = {s.t};
      row.insert(row.end(), x.begin(), x.end());
      row.insert(row.end(), e.data(), e.data() + 6);
      row.insert(row.end(), s.x.q.data(), s.x.q.data() + 6);
      row.insert(row.end(), lambda.begin(), lambda.end());
      row.insert(row.end(), tau.begin(), tau.end());
      row.push_back(s.s.pose.iterations);
      for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + number_text(row[k]);
      csv += "\n";
    }
    if (!opt->plot.empty()) {
      plot_panel pos{{7, 8, 9}, {"e_px", "e_py", "e_pz"}, "position error (mm)", 1e3};
      plot_panel rot{{10, 11, 12}, {"e_rx", "e_ry", "e_rz"}, "orientation error (mrad)", 1e3};
      plot_panel tau;
      tau.ylabel = "motor torque (N m)";
      for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k].rfind("tau", 0) == 0) {
          tau.columns.push_back(static_cast<int>(k));
          tau.titles.push_back(columns[k]);
        }
      plot_panels(csv, {pos, rot, tau},
                  m.name + ": simulation (" + opt->method + ", " +
                      (opt->controller == "none" ? std::string("feed-forward") : "computed torque kp " +
                                                                                     number_text(opt->kp) + " kd " +
                                                                                     number_text(opt->kd)) +
                      ", dt " + number_text(opt->dt) + " s)",
                  opt->plot);
    }
    if (opt->out.empty())
      std::cout << csv;
    else
      write_atomically(opt->out, csv);
  });
}

}  // namespace pkmdyn::cli
