// pkmdyn kinematics: inverse geometry, Jacobians and condition numbers at the
// home pose, and the margins to the workspace limits along a trajectory.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

#include "cli_common.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/legs/leg_type.hpp"

namespace pkmdyn::cli {

namespace {
struct kinematics_options {
  std::string config, trajectory, paper;
  int samples = 0;
};

platform_state pose_state(const std::array<double, 6>& x) {
  pose_coordinates c;
  c.x = x;
  return platform_state_from_coordinates(c);
}
}  // namespace

void add_kinematics(CLI::App& app) {
  auto opt = std::make_shared<kinematics_options>();
  auto* cmd = app.add_subcommand("kinematics", "IGM, Jacobians and condition numbers at home and along a trajectory");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--trajectory", opt->trajectory, "trajectory (YAML)");
  cmd->add_option("--paper", opt->paper, "a trajectory of the paper: A or B");
  cmd->add_option("--samples", opt->samples, "number of samples (overrides the trajectory's)");
  cmd->callback([opt] {
    const mechanism_description m = load_config(opt->config).description();
    Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
    if (m.home) {
      const platform_state s = pose_state(*m.home);
      const auto q = runtime::inverse_geometry(m, s);
      std::cout << "home pose p = (" << (*m.home)[0] << ", " << (*m.home)[1] << ", " << (*m.home)[2]
                << ") m, phi = (" << (*m.home)[3] << ", " << (*m.home)[4] << ", " << (*m.home)[5] << ") rad\n";
      for (std::size_t i = 0; i < m.legs.size(); ++i) {
        std::cout << "  leg " << m.legs[i].name << ": q = " << q[i].transpose() << "\n  J_3" << i + 1 << " (in B) =\n"
                  << runtime::leg_jacobian(m, static_cast<int>(i), q[i]).format(fmt) << "\n";
      }
      const auto jm = runtime::inverse_manipulator_jacobian(m, runtime::rotation_matrix(s.R), q);
      std::cout << "  J_M^-1 =\n" << jm.format(fmt) << "\n  cond(J_M^-1, angular columns / " << m.length_scale()
                << " m) = " << runtime::parallel_condition_number(m, jm) << "\n";
    }
    if (opt->trajectory.empty() && opt->paper.empty()) return;
    const trajectory_description tr = api::motion(opt->trajectory, opt->paper, opt->samples);
    double reach = std::numeric_limits<double>::infinity(), sinb = reach, sigma = reach, cond = 0, t_reach = 0,
           t_sin = 0, t_cond = 0;
    for (int k = 0; k < tr.samples; ++k) {
      const double t = tr.time(k);
      runtime::kinematic_margins g;
      try {
        g = runtime::margins(m, evaluate(tr, t));
      } catch (const kinematics_error& e) {
        throw kinematics_error(e.kind, e.leg, "t = " + std::to_string(t) + " s: " + e.what());
      }
      if (g.reach_margin < reach) reach = g.reach_margin, t_reach = t;
      if (g.branch_margin < sinb) sinb = g.branch_margin, t_sin = t;
      sigma = std::min(sigma, g.min_leg_sigma_ratio);
      if (g.jm_condition > cond) cond = g.jm_condition, t_cond = t;
    }
    std::printf("along the trajectory (%d samples over %g s):\n", tr.samples, tr.duration);
    // A margin no leg type has is left out rather than printed as inf.
    const auto texts = legs::margin_texts(m);
    if (std::isfinite(reach))
      std::printf("  %-33s = %.6g (t = %g s)\n", ("min reach " + texts[0]).c_str(), reach, t_reach);
    if (std::isfinite(sinb))
      std::printf("  %-33s = %.6g (t = %g s)\n", ("min branch " + texts[1]).c_str(), sinb, t_sin);
    std::printf("  min sigma_min/sigma_max of J_3i   = %.6g (limit %g)\n", sigma, m.limits.leg_condition);
    std::printf("  max cond of scaled J_M^-1         = %.6g (t = %g s, limit %g)\n", cond, t_cond,
                m.limits.parallel_condition);
  });
}

}  // namespace pkmdyn::cli
