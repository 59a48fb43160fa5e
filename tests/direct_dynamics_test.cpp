// The direct dynamic model (generator/direct_dynamics.cpp): I_M by NOC and by
// KI with unit accelerations agree and are symmetric positive definite; the
// direct model inverts the inverse models; the guards stop a nonphysical I_M.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "mepam_fixed.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "support/random_states.hpp"

using namespace pkmdyn;
namespace fx = pkmdyn::mepam::fixed;

namespace {

using mat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
using vec6 = Eigen::Matrix<double, 6, 1>;

const mechanism_description& mepam_config() {
  static const mechanism_description m = gen::load_mechanism("configs/mepam.yaml");
  return m;
}

struct flat {
  std::vector<double> q, qd, qdd;
  vec6 qdd_active, tdot;
};

flat flatten(const mechanism_state& s) {
  flat f;
  int a = 0;
  for (std::size_t i = 0; i < s.legs.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      f.q.push_back(s.legs[i].q[k]);
      f.qd.push_back(s.legs[i].qd[k]);
      f.qdd.push_back(s.legs[i].qdd[k]);
      if (k < 2) f.qdd_active[a++] = s.legs[i].qdd[k];  // MEPaM: R, R active, P passive
    }
  for (int k = 0; k < 3; ++k) {
    f.tdot[k] = s.platform.vdot[k];
    f.tdot[3 + k] = s.platform.omegadot[k];
  }
  return f;
}

// max |a - b| / max(|b|) over the entries: relative to the vector's size.
double rel(const vec6& a, const vec6& b) { return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300); }

vec6 idm_ki(const mechanism_state& s) {
  const flat f = flatten(s);
  const auto& p = s.platform;
  vec6 lambda;
  REQUIRE(fx::idm_ki_full(f.q.data(), f.qd.data(), f.qdd.data(), p.R.data(), p.p.data(), p.v.data(), p.omega.data(),
                          p.vdot.data(), p.omegadot.data(), s.wrench.data(), lambda.data()) == 0);
  return lambda;
}

using ddm_fn = int (*)(const double*, const double*, const double*, const double*, const double*, const double*,
                       double*, double*);

}  // namespace

TEST_CASE("I_M by NOC equals I_M by KI with unit accelerations, symmetric positive definite on 1000 random states",
          "[direct]") {
  const auto rs = test::random_states(mepam_config(), 1000, 777u, false);
  double diff = 0, asym = 0, min_ratio = 1e300;
  for (const auto& s : rs.states) {
    const flat f = flatten(s);
    mat6 noc, ki;
    REQUIRE(fx::inertia_noc_full(f.q.data(), s.platform.R.data(), s.platform.p.data(), noc.data()) == 0);
    REQUIRE(fx::inertia_ki_full(f.q.data(), s.platform.R.data(), s.platform.p.data(), ki.data()) == 0);
    const double scale = noc.cwiseAbs().maxCoeff();
    diff = std::max(diff, (ki - noc).cwiseAbs().maxCoeff() / scale);
    asym = std::max(asym, (noc - noc.transpose()).cwiseAbs().maxCoeff() / scale);
    const Eigen::SelfAdjointEigenSolver<mat6> eig(noc);
    min_ratio = std::min(min_ratio, eig.eigenvalues()[0] / eig.eigenvalues()[5]);
  }
  std::printf("[direct] I_M: KI vs NOC %.3e, asymmetry %.3e, min eigenvalue ratio %.3e\n", diff, asym, min_ratio);
  CHECK(diff < 1e-12);
  CHECK(asym < 1e-14);
  CHECK(min_ratio > 1e-6);
}

TEST_CASE("direct(inverse(x)) = x: the direct models give back the accelerations the inverse model was fed",
          "[direct]") {
  const auto rs = test::random_states(mepam_config(), 1000, 4242u, true);
  struct model {
    const char* name;
    ddm_fn f;
  };
  for (const model& d : {model{"ddm_noc_full", &fx::ddm_noc_full<double>}, model{"ddm_ki_full", &fx::ddm_ki_full<double>},
                         model{"ddm_noc_base", &fx::ddm_noc_base<double>}, model{"ddm_ki_base", &fx::ddm_ki_base<double>}}) {
    double e_qdd = 0, e_tdot = 0;
    for (const auto& s : rs.states) {
      const flat f = flatten(s);
      const vec6 lambda = idm_ki(s);
      vec6 qdd, tdot;
      const auto& p = s.platform;
      REQUIRE(d.f(p.R.data(), p.p.data(), p.v.data(), p.omega.data(), lambda.data(), s.wrench.data(), qdd.data(),
                  tdot.data()) == 0);
      e_qdd = std::max(e_qdd, rel(qdd, f.qdd_active));
      e_tdot = std::max(e_tdot, rel(tdot, f.tdot));
    }
    std::printf("[direct] %s: qddot_A %.3e, platform acceleration %.3e (relative, worst of 1000)\n", d.name, e_qdd,
                e_tdot);
    CHECK(e_qdd < 1e-9);
    CHECK(e_tdot < 1e-9);
  }
}

TEST_CASE("the direct model in inertia mode with the base parameters equals the fixed full one", "[direct][base]") {
  const auto& m = mepam_config();
  const auto ref = gen::compute_reference_values(m);
  const auto base = gen::base_parameters_by_rules(m);
  const gen::base_placement placement = gen::placement_of(base);
  const std::vector<double> chi_base = base.base_values(m.standard_parameters());
  const auto f = gen::build_function(m, "ddm_noc_base", gen::emission_mode::inertia, ref, &placement);
  const auto rs = test::random_states(m, 100, 99u, true);
  double err = 0;
  for (const auto& s : rs.states) {
    const vec6 lambda = idm_ki(s);
    const auto& p = s.platform;
    std::vector<std::vector<double>> out;
    REQUIRE(f.ir.evaluate({std::vector<double>(p.R.begin(), p.R.end()), std::vector<double>(p.p.begin(), p.p.end()),
                           std::vector<double>(p.v.begin(), p.v.end()),
                           std::vector<double>(p.omega.begin(), p.omega.end()),
                           std::vector<double>(lambda.data(), lambda.data() + 6),
                           std::vector<double>(s.wrench.begin(), s.wrench.end()), chi_base},
                          out) == 0);
    vec6 want, tdot;
    REQUIRE(fx::ddm_noc_full(p.R.data(), p.p.data(), p.v.data(), p.omega.data(), lambda.data(), s.wrench.data(),
                             want.data(), tdot.data()) == 0);
    err = std::max(err, rel(Eigen::Map<const vec6>(out[0].data()), want));
  }
  std::printf("[direct] ddm_noc_base (inertia, chi_base) vs ddm_noc_full (fixed): %.3e\n", err);
  CHECK(err < 1e-10);
}

TEST_CASE("a nonphysical inertia stops the direct model with status_inertia_singular, no NaN", "[direct][guards]") {
  const auto& m = mepam_config();
  const auto ref = gen::compute_reference_values(m);
  const auto f = gen::build_function(m, "ddm_noc_full", gen::emission_mode::inertia, ref);
  const mechanism_state s = test::random_states(m, 1, 5u, false).states.at(0);
  const auto& p = s.platform;
  std::vector<double> chi = m.standard_parameters();
  auto run = [&](const std::vector<double>& c, std::vector<std::vector<double>>& out) {
    return f.ir.evaluate({std::vector<double>(p.R.begin(), p.R.end()), std::vector<double>(p.p.begin(), p.p.end()),
                          std::vector<double>(p.v.begin(), p.v.end()), std::vector<double>(p.omega.begin(), p.omega.end()),
                          std::vector<double>(6, 1.0), std::vector<double>(6, 0.0), c},
                         out);
  };
  std::vector<std::vector<double>> out;
  REQUIRE(run(chi, out) == 0);
  for (double v : out[0]) CHECK(std::isfinite(v));
  // Every mass and inertia zero: I_M = 0.
  std::fill(chi.begin(), chi.end(), 0.0);
  CHECK(run(chi, out) == gen::status_inertia_singular);
  // A negative platform mass makes I_M indefinite.
  chi = m.standard_parameters();
  chi.back() = -100.0;
  CHECK(run(chi, out) == gen::status_inertia_singular);
}

TEST_CASE("the direct model refuses an unreachable pose with status_unreachable", "[direct][guards]") {
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> p{0, 0, 5.0};  // far above the legs' reach
  std::array<double, 3> z{0, 0, 0};
  std::array<double, 6> lambda{}, wrench{};
  vec6 qdd = vec6::Constant(-7.0), tdot;
  CHECK(fx::ddm_noc_full(R.data(), p.data(), z.data(), z.data(), lambda.data(), wrench.data(), qdd.data(),
                         tdot.data()) == fx::status_unreachable);
}
