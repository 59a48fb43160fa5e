// Identification against the independent oracle: the synthetic motor torques
// come from the MuJoCo reference (reference/) with the config's full standard
// parameters, its own leg states completed from the platform state, so the fit
// (tools/pkmdyn/identify.hpp, the generator's base regressor) must recover
// K chi, the base parameters the grouping rules make of them. A wrong grouping
// rule, a base parameter that is not a combination the torques see, or a
// regressor column of the wrong sign fails it; the generator's own idm_ki_base
// (identify_test.cpp) cannot see those.
//  - noise-free: every base parameter equals K chi (to 1e-6 of itself or 1e-6);
//  - 1% seeded Gaussian noise on each motor: every well-excited parameter
//    (relative standard deviation below 10%) lies within 3 sigma of K chi.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "pkmdyn/api.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "support/mujoco_torques.hpp"

using namespace pkmdyn;
namespace fs = std::filesystem;

namespace {

struct fixture {
  mechanism_description m;
  trajectory_description tr;
  ident::regressor_model regressor;
  std::vector<double> k_chi;  // K chi: the base values of the config's standard parameters

  fixture() {
    m = gen::load_mechanism(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
    tr = gen::load_trajectory(std::string(PKMDYN_SOURCE_DIR) + "/configs/trajectories/excitation.yaml");
    tr.samples = 401;
    regressor = api::interpreted_regressor(api::mechanism(m));
    const gen::base_parameter_set set = gen::base_parameters_by_rules(m);
    k_chi = set.base_values(m.standard_parameters());
  }
};

fixture& fx() {
  static fixture f;
  return f;
}

std::string mujoco_torques(double noise, unsigned seed) { return test::mujoco_torques_csv(fx().m, fx().tr, noise, seed); }

ident::identification_result identify(const std::string& name, const std::string& csv) {
  return api::identify(api::mechanism(fx().m), fx().tr, io::parse_samples(csv, name, fx().m), {}, &fx().regressor);
}

}  // namespace

TEST_CASE("identification from the MuJoCo reference's noise-free torques gives K chi", "[identify][reference]") {
  const auto r = identify("exact.csv", mujoco_torques(0.0, 1u));
  const auto& k_chi = fx().k_chi;
  REQUIRE(r.parameters.size() == k_chi.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < k_chi.size(); ++k) {
    const auto& p = r.parameters[k];
    INFO(p.name << ": estimate " << p.estimate << ", K chi " << k_chi[k]);
    // Zero base values (MY1_i): relative to 1e-6 (kg m, kg m^2, kg) instead.
    worst = std::max(worst, std::fabs(p.estimate - k_chi[k]) / std::max(std::fabs(k_chi[k]), 1e-6));
  }
  std::printf("identify from MuJoCo, noise-free: worst relative error %.2e, relative residual %.2e\n", worst,
              r.relative_residual);
  // The torques agree with the generated model to ~1e-15 relative, so the fit is
  // exact but for the conditioning of the regressor (condition number ~30).
  CHECK(worst < 1e-6);
  CHECK(r.relative_residual < 1e-10);
}

TEST_CASE("identification from the MuJoCo reference's noisy torques: K chi within 3 sigma", "[identify][reference]") {
  const auto r = identify("noisy.csv", mujoco_torques(0.01, 20261217u));
  const auto& k_chi = fx().k_chi;
  REQUIRE(r.parameters.size() == k_chi.size());
  int well = 0;
  for (std::size_t k = 0; k < k_chi.size(); ++k) {
    const auto& p = r.parameters[k];
    INFO(p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", K chi " << k_chi[k]);
    CHECK(p.config_value == Approx(k_chi[k]).epsilon(1e-12));
    if (p.relative_std < 0.10) {
      ++well;
      CHECK(std::fabs(p.estimate - k_chi[k]) <= 3 * p.std_dev);
    }
  }
  std::printf("identify from MuJoCo, 1%% noise: %d of %zu parameters well excited (relative std < 10%%)\n", well,
              k_chi.size());
  // The test is vacuous if nothing is well excited: at least half the set must be.
  CHECK(well >= static_cast<int>(k_chi.size()) / 2);
}
