// The derived models, evaluated by the generator's own interpreter, against the
// independent reference torques of the paper's trajectories.
#include <catch2/catch.hpp>

#include <cmath>

#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/reference_csv.hpp"

using namespace pkmdyn;

namespace {

std::vector<std::vector<double>> platform_inputs(const platform_state& s, bool wrench) {
  std::vector<std::vector<double>> in = {std::vector<double>(s.R.begin(), s.R.end()),
                                         std::vector<double>(s.p.begin(), s.p.end()),
                                         std::vector<double>(s.v.begin(), s.v.end()),
                                         std::vector<double>(s.omega.begin(), s.omega.end()),
                                         std::vector<double>(s.vdot.begin(), s.vdot.end()),
                                         std::vector<double>(s.omegadot.begin(), s.omegadot.end())};
  if (wrench) in.push_back(std::vector<double>(6, 0.0));
  return in;
}

}  // namespace

TEST_CASE("pipelines reproduce the reference torques of trajectories A and B") {
  const auto mech = gen::load_mechanism("configs/mepam.yaml");
  const auto ref = gen::compute_reference_values(mech);
  for (const char* name : {"pipeline_ki_full", "pipeline_noc_full"}) {
    const auto f = gen::build_function(mech, name, gen::emission_mode::fixed, ref);
    for (char which : {'A', 'B'}) {
      const auto table = test::read_csv(std::string("tests/data/paper") + which + ".csv");
      const auto traj = paper_trajectory(which);
      const int lam0 = table.column("lambda_1a");
      const int q0 = table.column("beta_1a");
      std::vector<std::vector<double>> got(6), want(6), gotq(9), wantq(9);
      for (const auto& row : table.rows) {
        std::vector<std::vector<double>> out;
        REQUIRE(f.ir.evaluate(platform_inputs(evaluate(traj, row[0]), true), out) == 0);
        for (int k = 0; k < 6; ++k) {
          got[k].push_back(out[1][k]);
          want[k].push_back(row[lam0 + k]);
        }
        for (int k = 0; k < 9; ++k) {
          gotq[k].push_back(out[0][k]);
          wantq[k].push_back(row[q0 + k]);
        }
      }
      for (int k = 0; k < 9; ++k) CHECK(test::relative_column_error(gotq[k], wantq[k]) < 1e-12);
      for (int k = 0; k < 6; ++k) {
        INFO(name << " trajectory " << which << " lambda " << k);
        CHECK(test::relative_column_error(got[k], want[k]) < 1e-9);
      }
    }
  }
}

TEST_CASE("the KI model with the factorisation of J_M^-1 given equals the full KI model") {
  const auto mech = gen::load_mechanism("configs/mepam.yaml");
  const auto ref = gen::compute_reference_values(mech);
  const auto jm = gen::build_function(mech, "jm_lu", gen::emission_mode::inertia, ref);
  const auto kin = gen::build_function(mech, "kinematics", gen::emission_mode::fixed, ref);
  const auto whole = gen::build_function(mech, "idm_ki_full", gen::emission_mode::inertia, ref);
  const auto given = gen::build_function(mech, "idm_ki_full_lu", gen::emission_mode::inertia, ref);
  const std::vector<double> chi = mech.standard_parameters();
  const auto traj = paper_trajectory('B');
  for (double t = 0; t < 10; t += 0.37) {
    const auto s = evaluate(traj, t);
    auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
    const std::vector<double> R(s.R.begin(), s.R.end());
    std::vector<std::vector<double>> k, lu, a, b;
    REQUIRE(kin.ir.evaluate({R, v(s.p), v(s.v), v(s.omega), v(s.vdot), v(s.omegadot)}, k) == 0);
    REQUIRE(jm.ir.evaluate({k[0], R, v(s.p)}, lu) == 0);
    const std::vector<double> wrench = {0.3, -0.2, 1.0, 0.01, 0.02, -0.03};
    std::vector<std::vector<double>> in = {k[0], k[1], k[2], R, v(s.p), v(s.v), v(s.omega), v(s.vdot),
                                           v(s.omegadot), wrench, chi};
    REQUIRE(whole.ir.evaluate(in, a) == 0);
    in.push_back(lu[0]);
    REQUIRE(given.ir.evaluate(in, b) == 0);
    // Relative to the largest torque (interfaces.md section 3).
    double scale = 0.0;
    for (int r = 0; r < 6; ++r) scale = std::max(scale, std::abs(a[0][r]));
    for (int r = 0; r < 6; ++r) CHECK(std::abs(b[0][r] - a[0][r]) <= 1e-12 * scale);
  }
}
