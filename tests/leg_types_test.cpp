// The leg types beyond MEPaM's (U-P, R-U, P-U) on mechanisms whose six legs all
// differ and whose bodies have their centres of mass off every joint axis
// (tests/data/legs/make_irregular.py), each checked against what it shares
// nothing with:
//  - the MuJoCo reference (reference/), which completes its own leg state from
//    the platform state (Newton on its sites, its own rates and accelerations),
//    along a trajectory and on 1000 seeded random states: pipelines to 1e-8;
//  - KI = NOC (projection and dense), base = full, to 1e-10;
//  - power balance lambda . qd_active = dE/dt (energy from the bodies' frames);
//  - base parameters: the rules' count = the numeric rank of the regressor;
//  - the direct models invert the inverse one, the direct geometry the inverse;
//  - identification from the reference's noisy torques recovers K chi within
//    3 sigma.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pkmdyn/api.hpp"
#include "pkmdyn/forward_geometry.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/generator/regressor.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/legs/leg_type.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/mechanical_energy.hpp"
#include "support/mujoco_torques.hpp"
#include "support/random_states.hpp"

using namespace pkmdyn;

namespace {

struct robot {
  legs::leg_type type;
  std::string stem;  // tests/data/legs/<stem>.yaml and <stem>-traj.yaml
};

const std::vector<robot> robots = {{legs::leg_type::u_p, "gough_stewart_irregular"},
                                   {legs::leg_type::r_u, "hexa_irregular"},
                                   {legs::leg_type::p_u, "hexaglide_irregular"}};

std::vector<double> vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// The platform inputs of a pipeline: R, p, v, omega, vdot, omegadot, wrench.
std::vector<std::vector<double>> platform_inputs(const platform_state& s, const std::array<double, 6>& wrench = {}) {
  return {std::vector<double>(s.R.begin(), s.R.end()), vec(s.p), vec(s.v), vec(s.omega), vec(s.vdot),
          vec(s.omegadot), std::vector<double>(wrench.begin(), wrench.end())};
}

// Everything derived once per robot (interpreted, fixed and inertia modes).
struct fixture {
  mechanism_description m;
  trajectory_description tr;
  gen::reference_values ref;
  gen::base_parameter_set set;
  gen::base_placement placement;
  std::map<std::string, gen::model_function> fixed, inertia;

  explicit fixture(const std::string& stem) {
    const std::string dir = std::string(PKMDYN_SOURCE_DIR) + "/tests/data/legs/";
    m = gen::load_mechanism(dir + stem + ".yaml");
    tr = gen::load_trajectory(dir + stem + "-traj.yaml");
    ref = gen::compute_reference_values(m);
    set = gen::base_parameters_by_rules(m);
    placement = gen::placement_of(set);
  }
  const gen::model_function& f(const std::string& name, gen::emission_mode mode = gen::emission_mode::fixed) {
    auto& cache = mode == gen::emission_mode::fixed ? fixed : inertia;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, gen::build_function(m, name, mode, ref, &placement)).first;
    return it->second;
  }
};

fixture& fx(const std::string& stem) {
  static std::map<std::string, std::unique_ptr<fixture>> all;
  auto& p = all[stem];
  if (!p) p = std::make_unique<fixture>(stem);
  return *p;
}

std::vector<double> active_rates(const mechanism_description& m, const mechanism_state& s) {
  std::vector<double> r;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k)
      if (m.legs[i].joints[k].active) r.push_back(s.legs[i].qd[k]);
  return r;
}

// Seeded random states about home (pose within 1.5 cm and 5 deg, rates and
// accelerations of the same amplitudes at 2 Hz), kept where the runtime's
// margins are away from the limits (near them the models agree only to the
// conditioning, which is not what is tested): test::random_states' rule.
std::vector<platform_state> random_states(const mechanism_description& m, int count, unsigned seed) {
  const double deg5 = 5 * test::pi / 180;
  const test::state_spread spread{{0.015, 0.015, 0.015, deg5, deg5, deg5}, 4 * test::pi};
  std::vector<platform_state> out;
  for (const auto& s : test::random_states(m, count, seed, false, spread).states) out.push_back(s.platform);
  return out;
}

// max |a - b| / max |b| over columns of equal length.
struct relative_error {
  double num = 0, den = 0;
  void add(double a, double b) {
    num = std::max(num, std::abs(a - b));
    den = std::max(den, std::abs(b));
  }
  double value() const { return den > 0 ? num / den : num; }
};

}  // namespace

TEST_CASE("leg types: the irregular mechanisms are recognised as their types", "[leg_types]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    for (const auto& leg : f.m.legs) {
      INFO(r.stem << " leg " << leg.name);
      CHECK(legs::type_of(leg) == r.type);
    }
  }
}

TEST_CASE("leg types: pipelines = the MuJoCo reference along the trajectory and on 1000 random states",
          "[leg_types][mujoco]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    reference::mujoco_reference mj(f.m);
    std::vector<platform_state> states;
    for (int s = 0; s < f.tr.samples; ++s) states.push_back(evaluate(f.tr, f.tr.time(s)));
    const std::size_t along = states.size();
    for (const auto& s : random_states(f.m, 1000, 20261217u)) states.push_back(s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const char* name : {"pipeline_ki_full", "pipeline_noc_full"}) {
      const auto& fn = f.f(name);
      relative_error eq_traj, el_traj, eq_rand, el_rand;
      for (std::size_t k = 0; k < states.size(); ++k) {
        // Random states carry a random external wrench too.
        std::array<double, 6> wr{};
        if (k >= along)
          for (int j = 0; j < 6; ++j) wr[j] = (j < 3 ? 5.0 : 0.3) * u(rng);
        std::vector<std::vector<double>> out;
        REQUIRE(fn.ir.evaluate(platform_inputs(states[k], wr), out) == 0);
        const mechanism_state want = mj.complete_state(states[k], wr);
        const Eigen::Matrix<double, 6, 1> lambda = mj.inverse_dynamics(want);
        auto& eq = k < along ? eq_traj : eq_rand;
        auto& el = k < along ? el_traj : el_rand;
        for (std::size_t i = 0; i < f.m.legs.size(); ++i)
          for (std::size_t j = 0; j < 3; ++j) eq.add(out[0][3 * i + j], want.legs[i].q[j]);
        for (int j = 0; j < 6; ++j) el.add(out[1][j], lambda[j]);
      }
      std::printf("[leg_types] %s %s vs MuJoCo: trajectory q %.2g lambda %.2g; %zu random states q %.2g lambda %.2g\n",
                  r.stem.c_str(), name, eq_traj.value(), el_traj.value(), states.size() - along, eq_rand.value(),
                  el_rand.value());
      CHECK(eq_traj.value() < 1e-8);
      CHECK(el_traj.value() < 1e-8);
      CHECK(eq_rand.value() < 1e-8);
      CHECK(el_rand.value() < 1e-8);
    }
  }
}

TEST_CASE("leg types: KI = NOC (projection and dense), base = full, inertia mode", "[leg_types]") {
  const std::vector<std::string> names = {"idm_ki_full", "idm_noc_full", "idm_noc_full_dense", "idm_ki_base",
                                          "idm_noc_base"};
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    const std::vector<double> chi = f.m.standard_parameters(), chi_base = f.set.base_values(chi);
    std::vector<relative_error> e(names.size());
    for (int s = 0; s < f.tr.samples; s += 2) {
      const mechanism_state st = runtime::solve_kinematics(f.m, evaluate(f.tr, f.tr.time(s)));
      std::vector<double> q, qd, qdd;
      for (const auto& leg : st.legs) {
        q.insert(q.end(), leg.q.begin(), leg.q.end());
        qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
        qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
      }
      std::vector<std::vector<double>> first;
      for (std::size_t k = 0; k < names.size(); ++k) {
        const bool base = names[k].find("_base") != std::string::npos;
        auto in = platform_inputs(st.platform);
        in.insert(in.begin(), {q, qd, qdd});
        in.push_back(base ? chi_base : chi);
        std::vector<std::vector<double>> out;
        REQUIRE(f.f(names[k], gen::emission_mode::inertia).ir.evaluate(in, out) == 0);
        if (k == 0) first = out;
        for (int j = 0; j < 6; ++j) e[k].add(out[0][j], first[0][j]);
      }
    }
    for (std::size_t k = 1; k < names.size(); ++k) {
      INFO(r.stem << " " << names[k] << " against idm_ki_full: " << e[k].value());
      CHECK(e[k].value() < 1e-10);
    }
    std::printf("[leg_types] %s: KI = NOC = dense = base to %.2g\n", r.stem.c_str(),
                std::max({e[1].value(), e[2].value(), e[3].value(), e[4].value()}));
  }
}

TEST_CASE("leg types: power balance lambda . qd_active = dE/dt along the trajectory", "[leg_types]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    const auto& fn = f.f("pipeline_ki_full");
    auto state = [&](double t) { return runtime::solve_kinematics(f.m, evaluate(f.tr, t)); };
    relative_error e;
    for (int k = 2; k < f.tr.samples - 2; k += 3) {
      const double t = f.tr.time(k);
      const mechanism_state st = state(t);
      std::vector<std::vector<double>> out;
      REQUIRE(fn.ir.evaluate(platform_inputs(st.platform), out) == 0);
      const std::vector<double> rates = active_rates(f.m, st);
      double power = 0;
      for (int j = 0; j < 6; ++j) power += out[1][j] * rates[j];
      const double de = test::derivative([&](double x) { return test::own_energy(f.m, state(x)); }, t, 2e-3);
      e.add(power, de);
    }
    std::printf("[leg_types] %s power balance: max |lambda . qd - dE/dt| / max |dE/dt| = %.2g\n", r.stem.c_str(),
                e.value());
    CHECK(e.value() < 1e-9);
  }
}

TEST_CASE("leg types: base parameters from the rules = the numeric rank of the regressor", "[leg_types]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    gen::grouping_options rules_only;
    rules_only.numeric_completion = false;
    const auto by_rules = gen::base_parameters_by_rules(f.m, rules_only);
    const auto rank = gen::check_minimality(f.m, f.set);
    std::printf("[leg_types] %s base parameters: %zu from the rules alone, %zu with numeric completion, numeric rank "
                "%d, base regressor reproduces the full one to %.2g\n",
                r.stem.c_str(), by_rules.parameters.size(), f.set.parameters.size(), rank.numeric_rank,
                rank.reconstruction_error);
    CHECK(static_cast<int>(f.set.parameters.size()) == rank.numeric_rank);
    CHECK(rank.reconstruction_error < 1e-10);
  }
}

TEST_CASE("leg types: the direct models invert the inverse one, the direct geometry the inverse", "[leg_types]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    const auto& idm = f.f("pipeline_ki_full");
    for (const char* name : {"ddm_ki_full", "ddm_noc_full"}) {
      const auto& ddm = f.f(name);
      relative_error e;
      for (int k = 0; k < f.tr.samples; k += 4) {
        const platform_state ps = evaluate(f.tr, f.tr.time(k));
        const auto in = platform_inputs(ps);
        std::vector<std::vector<double>> out, back;
        REQUIRE(idm.ir.evaluate(in, out) == 0);
        REQUIRE(ddm.ir.evaluate({in[0], in[1], in[2], in[3], out[1], in[6]}, back) == 0);
        for (int j = 0; j < 3; ++j) {
          e.add(back[1][j], ps.vdot[j]);
          e.add(back[1][j + 3], ps.omegadot[j]);
        }
      }
      std::printf("[leg_types] %s %s(pipeline_ki_full) = platform accelerations to %.2g\n", r.stem.c_str(), name,
                  e.value());
      CHECK(e.value() < 1e-10);
    }
    // DGM(IGM): the platform pose back from the six active joint values.
    double worst = 0;
    const platform_state h = evaluate(f.tr, 0.0);
    for (int k = 0; k < f.tr.samples; k += 4) {
      const platform_state ps = evaluate(f.tr, f.tr.time(k));
      const auto q = runtime::inverse_geometry(f.m, ps);
      const auto g = runtime::forward_geometry(f.m, runtime::active_joints(f.m, q), runtime::rotation_matrix(h.R),
                                               runtime::to_vector(h.p), runtime::inverse_geometry(f.m, h));
      worst = std::max({worst, (g.p - runtime::to_vector(ps.p)).cwiseAbs().maxCoeff(),
                        (g.R - runtime::rotation_matrix(ps.R)).cwiseAbs().maxCoeff()});
    }
    std::printf("[leg_types] %s DGM(IGM) = pose to %.2g (m, 1)\n", r.stem.c_str(), worst);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("leg types: identification from the MuJoCo reference's torques recovers K chi", "[leg_types][identify]") {
  for (const auto& r : robots) {
    auto& f = fx(r.stem);
    // An exciting motion about home: six harmonics, 10 s.
    trajectory_description tr = f.tr;
    tr.duration = 10;
    tr.samples = 1001;
    tr.n = {3, 5, 2, 7, 4, 6};
    for (int k = 0; k < 6; ++k) tr.amplitude[k] = k < 3 ? 0.02 : 6 * 3.14159265358979 / 180;
    auto csv_with_noise = [&](double noise) { return test::mujoco_torques_csv(f.m, tr, noise, 20261217u); };
    const api::mechanism am(f.m);
    const ident::regressor_model regressor = api::interpreted_regressor(am);
    const std::vector<double> k_chi = f.set.base_values(f.m.standard_parameters());
    // 1% noise: the estimator is unbiased, so each estimate lies within 4 sigma
    // of K chi but for a chance of 6e-5 (under 1% for all ~100 of them), and
    // the well-excited ones (relative std below 10%) within 3 sigma.
    const auto result = api::identify(am, tr, io::parse_samples(csv_with_noise(0.01), r.stem + ".csv", f.m), {},
                                      &regressor);
    REQUIRE(result.parameters.size() == k_chi.size());
    int well = 0;
    double worst_sigma = 0;
    for (std::size_t k = 0; k < k_chi.size(); ++k) {
      const auto& p = result.parameters[k];
      INFO(r.stem << " " << p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", K chi " << k_chi[k]);
      const double z = std::fabs(p.estimate - k_chi[k]) / p.std_dev;
      worst_sigma = std::max(worst_sigma, z);
      CHECK(z <= 4);
      if (p.relative_std < 0.10) {
        ++well;
        CHECK(z <= 3);
      }
    }
    std::printf("[leg_types] %s identification, 1%% noise: every estimate within %.2g sigma of K chi; %d of %zu well "
                "excited\n",
                r.stem.c_str(), worst_sigma, well, k_chi.size());
    {
      // Noise-free: the fit is exact but for the rounding of the reference's
      // torques (1e-15 relative, 1e-13 of the 1% noise above), so each error is
      // under 1e-8 of that parameter's standard deviation at 1% noise.
      const auto exact = api::identify(am, tr, io::parse_samples(csv_with_noise(0.0), r.stem + ".csv", f.m), {},
                                       &regressor);
      REQUIRE(exact.parameters.size() == k_chi.size());
      double worst = 0;
      for (std::size_t k = 0; k < k_chi.size(); ++k) {
        const auto& p = exact.parameters[k];
        INFO(r.stem << " " << p.name << ": estimate " << p.estimate << ", K chi " << k_chi[k]);
        const double e = std::fabs(p.estimate - k_chi[k]) / result.parameters[k].std_dev;
        worst = std::max(worst, e);
        CHECK(e < 1e-8);
      }
      std::printf("[leg_types] %s identification, noise-free: worst error %.2g of the parameter's 1%%-noise sigma; "
                  "relative residual %.2g\n",
                  r.stem.c_str(), worst, exact.relative_residual);
      CHECK(exact.relative_residual < 1e-10);
    }
  }
}
