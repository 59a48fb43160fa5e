// pkmdyn torques: joint torques along a trajectory, for any valid config,
// by evaluating the derived model directly (no rebuild).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include "cli_common.hpp"
#include "identify.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/kinematics.hpp"

namespace pkmdyn::cli {

namespace {

struct torques_options {
  std::string config, trajectory, paper, method = "ki", params = "full", out, plot;
  int samples = 0;
  double noise = 0.0;
  unsigned seed = 1;
};

}  // namespace

void add_torques(CLI::App& app) {
  auto opt = std::make_shared<torques_options>();
  auto* cmd = app.add_subcommand("torques", "joint and motor torques along a trajectory");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--trajectory", opt->trajectory, "trajectory (YAML, interfaces.md section 2)");
  cmd->add_option("--paper", opt->paper, "a trajectory of the paper: A or B");
  cmd->add_option("--samples", opt->samples, "number of samples (overrides the trajectory's)");
  cmd->add_option("--method", opt->method, "ki or noc")->check(CLI::IsMember({"ki", "noc"}))->capture_default_str();
  cmd->add_option("--params", opt->params, "full or base")->check(CLI::IsMember({"full", "base"}))->capture_default_str();
  cmd->add_option("--out", opt->out, "output CSV (default: stdout)");
  cmd->add_option("--plot", opt->plot, "PNG plot of the motor torques");
  cmd->add_option("--noise", opt->noise,
                  "add Gaussian noise of this fraction of each motor's RMS torque to tau (synthetic measurements)");
  cmd->add_option("--seed", opt->seed, "seed of the noise")->capture_default_str();
  cmd->callback([opt] {
    const mechanism_description m = load_config(opt->config.empty() ? default_config() : opt->config);
    const trajectory_description tr = load_motion(opt->trajectory, opt->paper, opt->samples);
    const gen::reference_values ref = gen::compute_reference_values(m);
    std::vector<double> chi = m.standard_parameters();
    gen::base_placement placement;
    if (opt->params == "base") {
      const gen::base_parameter_set set = gen::base_parameters_by_rules(m);
      placement = gen::placement_of(set);
      chi = set.base_values(chi);
    }
    const std::string name = "idm_" + opt->method + "_" + opt->params;
    const gen::model_function f = gen::build_function(m, name, gen::emission_mode::inertia, ref, &placement);

    const auto columns = ident::torque_csv_columns(m);
    std::string csv;
    for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + columns[k];
    csv += "\n";
    if (!(opt->noise >= 0) || !std::isfinite(opt->noise))
      throw input_error("--noise: expected a fraction >= 0, got " + number_text(opt->noise));
    std::vector<std::vector<double>> rows;
    std::vector<Eigen::Vector3d> seed;
    for (int s = 0; s < tr.samples; ++s) {
      const double t = tr.time(s);
      const pose_coordinates pc = evaluate_coordinates(tr, t);
      const platform_state ps = platform_state_from_coordinates(pc);
      mechanism_state st;
      try {
        st = runtime::solve_kinematics(m, ps, seed);
      } catch (const kinematics_error& e) {
        throw kinematics_error(e.kind, e.leg, "t = " + number_text(t) + " s: " + e.what());
      }
      seed.clear();
      std::vector<double> q, qd, qdd;
      for (const auto& leg : st.legs) {
        q.insert(q.end(), leg.q.begin(), leg.q.end());
        qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
        qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
        seed.emplace_back(leg.q[0], leg.q[1], leg.q[2]);
      }
      auto vec = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
      std::vector<std::vector<double>> in = {q,
                                             qd,
                                             qdd,
                                             std::vector<double>(ps.R.begin(), ps.R.end()),
                                             vec(ps.p),
                                             vec(ps.v),
                                             vec(ps.omega),
                                             vec(ps.vdot),
                                             vec(ps.omegadot),
                                             std::vector<double>(st.wrench.begin(), st.wrench.end()),
                                             chi};
      std::vector<std::vector<double>> out;
      const int status = f.ir.evaluate(in, out);
      if (status != 0) throw kinematics_error(kinematic_failure::parallel_singular, -1,
                                              "t = " + number_text(t) + " s: " + status_text(status));
      const std::vector<double>& lambda = out[0];
      const std::vector<double> tau = motor_torques(m, lambda);
      std::vector<double> row = {t};
      row.insert(row.end(), pc.x.begin(), pc.x.end());
      row.insert(row.end(), q.begin(), q.end());
      row.insert(row.end(), lambda.begin(), lambda.end());
      row.insert(row.end(), tau.begin(), tau.end());
      for (std::size_t k = 0; k < row.size(); ++k)
        if (!std::isfinite(row[k]))
          throw kinematics_error(kinematic_failure::parallel_singular, -1,
                                 "t = " + number_text(t) + " s: " + columns[k] + " is not finite");
      rows.push_back(row);
    }
    if (opt->noise > 0) {
      // Noise on the motor torques only, scaled per motor by its RMS along the trajectory.
      std::mt19937 rng(opt->seed);
      std::normal_distribution<double> gauss(0.0, 1.0);
      for (std::size_t k = 0; k < columns.size(); ++k) {
        if (columns[k].rfind("tau", 0) != 0) continue;
        double rms = 0;
        for (const auto& r : rows) rms += r[k] * r[k];
        rms = std::sqrt(rms / static_cast<double>(rows.size()));
        for (auto& r : rows) r[k] += opt->noise * rms * gauss(rng);
      }
    }
    for (const auto& row : rows) {
      for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + number_text(row[k]);
      csv += "\n";
    }
    if (!opt->plot.empty()) {
      std::vector<int> cols;
      std::vector<std::string> titles;
      for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k].rfind("tau", 0) == 0) {
          cols.push_back(static_cast<int>(k));
          titles.push_back(columns[k]);
        }
      plot_csv(csv, cols, titles, "motor torque (N m)",
               m.name + ": motor torques (" + opt->method + ", " + opt->params + " parameters)", opt->plot);
    }
    if (opt->out.empty())
      std::cout << csv;
    else
      write_atomically(opt->out, csv);
  });
}

}  // namespace pkmdyn::cli
