// Identification (identification/, the regressor as a callable) with MEPaM's
// compiled fixed-mode regressor_base<double> behind api::compiled_function, on
// synthetic torques from the MuJoCo reference (tests/support/mujoco_torques.hpp)
// with the config's standard parameters, so the fit must recover K chi, the base
// parameters the grouping rules make of them. The derived model serves only to
// check the compiled code's metadata and is gone before identification, so the
// identification path runs the compiled code, runtime::solve_kinematics and the
// least squares: no derived program, no GiNaC.
//  - noise-free: every base parameter equals K chi (to 1e-6 of itself or 1e-6);
//  - 1% seeded Gaussian noise on each motor: every well-excited parameter
//    (relative standard deviation below 10%) lies within 3 sigma of K chi, and
//    the estimates and their sigmas equal those of the interpreted regressor's
//    identification on the same data far inside the error bars.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mepam_fixed.hpp"
#include "pkmdyn/api.hpp"
#include "pkmdyn/api/compiled_function.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/identification/identify.hpp"
#include "support/mujoco_torques.hpp"

using namespace pkmdyn;

namespace {

struct fixture {
  api::mechanism m = api::mechanism::load("configs/mepam.yaml");
  trajectory_description tr = api::load_trajectory("configs/trajectories/excitation.yaml");
  std::vector<double> k_chi;  // K chi: the base values of the config's standard parameters
  ident::regressor_model compiled, interpreted;

  fixture() {
    tr.samples = 401;
    const mechanism_description& d = m.description();
    k_chi = gen::base_parameters_by_rules(d).base_values(d.standard_parameters());
    {
      const api::model f = api::derive(m, api::function_spec::from_name("regressor_base", api::emission_mode::fixed));
      compiled = api::regressor(
          m, std::make_shared<const api::compiled_function>(PKMDYN_COMPILE_CPP(f, pkmdyn::mepam::fixed, regressor_base)));
    }
    interpreted = api::interpreted_regressor(m);
  }
};

fixture& fx() {
  static fixture f;
  return f;
}

ident::identification_result identify(const ident::regressor_model& regressor, const std::string& name,
                                      const std::string& csv) {
  const mechanism_description& d = fx().m.description();
  const ident::linear_system sys = ident::stack_regressor(d, regressor, fx().tr, io::parse_samples(csv, name, d));
  return ident::solve(sys, {}, name);
}

}  // namespace

TEST_CASE("compiled-regressor identification from the MuJoCo reference's noise-free torques gives K chi",
          "[identify][compiled]") {
  const auto r = identify(fx().compiled, "exact.csv", test::mujoco_torques_csv(fx().m.description(), fx().tr, 0.0, 1u));
  const auto& k_chi = fx().k_chi;
  REQUIRE(r.parameters.size() == k_chi.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < k_chi.size(); ++k) {
    const auto& p = r.parameters[k];
    INFO(p.name << ": estimate " << p.estimate << ", K chi " << k_chi[k]);
    // Zero base values (MY1_i): relative to 1e-6 (kg m, kg m^2, kg) instead.
    worst = std::max(worst, std::fabs(p.estimate - k_chi[k]) / std::max(std::fabs(k_chi[k]), 1e-6));
  }
  std::printf("identify with the compiled regressor, noise-free: worst relative error %.2e, relative residual %.2e\n",
              worst, r.relative_residual);
  CHECK(worst < 1e-6);
  CHECK(r.relative_residual < 1e-10);
}

TEST_CASE("compiled-regressor identification from noisy MuJoCo torques: K chi within 3 sigma, as interpreted",
          "[identify][compiled]") {
  const std::string csv = test::mujoco_torques_csv(fx().m.description(), fx().tr, 0.01, 20261217u);
  const auto c = identify(fx().compiled, "noisy.csv", csv);
  const auto i = identify(fx().interpreted, "noisy.csv", csv);
  const auto& k_chi = fx().k_chi;
  REQUIRE(c.parameters.size() == k_chi.size());
  REQUIRE(i.parameters.size() == k_chi.size());
  int well = 0;
  double worst_sigma = 0.0, worst_std = 0.0;  // |compiled - interpreted| in sigmas; relative difference of the sigmas
  for (std::size_t k = 0; k < k_chi.size(); ++k) {
    const auto& p = c.parameters[k];
    const auto& q = i.parameters[k];
    INFO(p.name << ": compiled " << p.estimate << " +- " << p.std_dev << ", interpreted " << q.estimate << " +- "
                << q.std_dev << ", K chi " << k_chi[k]);
    CHECK(p.name == q.name);
    CHECK(p.config_value == Approx(k_chi[k]).epsilon(1e-12));
    if (p.relative_std < 0.10) {
      ++well;
      CHECK(std::fabs(p.estimate - k_chi[k]) <= 3 * p.std_dev);
    }
    REQUIRE(q.std_dev > 0);
    worst_sigma = std::max(worst_sigma, std::fabs(p.estimate - q.estimate) / q.std_dev);
    worst_std = std::max(worst_std, std::fabs(p.std_dev - q.std_dev) / q.std_dev);
  }
  std::printf("identify with the compiled regressor, 1%% noise: %d of %zu well excited; against the interpreted "
              "regressor: estimates within %.2e sigma, sigmas within %.2e relative\n",
              well, k_chi.size(), worst_sigma, worst_std);
  // The test is vacuous if nothing is well excited: at least half the set must be.
  CHECK(well >= static_cast<int>(k_chi.size()) / 2);
  // The two regressors agree to rounding (compiled_function_test), so the two
  // fits differ by rounding amplified by the conditioning: far below a sigma.
  CHECK(worst_sigma < 1e-6);
  CHECK(worst_std < 1e-6);
  CHECK(c.rank == i.rank);
}
