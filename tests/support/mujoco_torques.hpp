// Synthetic measurements from the independent oracle: the `pkmdyn torques` CSV
// of the MuJoCo reference (reference/) along a trajectory, with the config's
// full standard parameters and its own leg states completed from the platform
// state, tau = A^-T lambda per leg (api::motor_torques, the config's `motors`),
// plus seeded Gaussian noise of `noise` x each motor's RMS torque.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "pkmdyn/api.hpp"
#include "pkmdyn/description.hpp"
#include "pkmdyn/io/csv.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::test {

inline std::string mujoco_torques_csv(const mechanism_description& m, const trajectory_description& tr, double noise,
                                      unsigned seed) {
  reference::mujoco_reference mj(m);
  std::vector<std::vector<double>> rows;
  std::vector<double> ss(6, 0.0);
  for (int s = 0; s < tr.samples; ++s) {
    const double t = tr.time(s);
    const pose_coordinates pc = evaluate_coordinates(tr, t);
    const mechanism_state st = mj.complete_state(platform_state_from_coordinates(pc));
    const Eigen::Matrix<double, 6, 1> lambda = mj.inverse_dynamics(st);
    std::vector<double> row = {t};
    row.insert(row.end(), pc.x.begin(), pc.x.end());
    for (const auto& leg : st.legs) row.insert(row.end(), leg.q.begin(), leg.q.end());
    for (int k = 0; k < 6; ++k) row.push_back(lambda[k]);
    for (double tau : api::motor_torques(m, std::vector<double>(lambda.data(), lambda.data() + 6))) row.push_back(tau);
    for (int j = 0; j < 6; ++j) ss[j] += row[row.size() - 6 + j] * row[row.size() - 6 + j];
    rows.push_back(row);
  }
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto& row : rows)
    for (int j = 0; j < 6; ++j) row[row.size() - 6 + j] += noise * std::sqrt(ss[j] / tr.samples) * normal(gen);
  const auto columns = io::torque_columns(m);
  std::string csv;
  for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + columns[k];
  csv += "\n";
  char buf[40];
  for (const auto& row : rows) {
    REQUIRE(row.size() == columns.size());
    for (std::size_t k = 0; k < row.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", row[k]);
      csv += (k ? "," : "") + std::string(buf);
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace pkmdyn::test
