// Energy functions (Eq. 49 corrected) and the exact identity tests behind the
// grouping rules.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "pkmdyn/generator/energy.hpp"

using namespace pkmdyn::gen;
using namespace pkmdyn::gen::inertial;
using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::numeric;
using GiNaC::Pi;
using pkmdyn::joint_type;

namespace {

// A MEPaM leg (mepam-model.md section 2) with symbolic lengths; alpha_2 given.
std::vector<kk_row> mepam_leg(const ex& alpha2, const GiNaC::symbol& wz, const GiNaC::symbol& r1,
                              const GiNaC::symbol& d2, const GiNaC::symbol& d3) {
  kk_row j1, j2, j3;
  j1.gamma = Pi / 2;
  j1.b = wz;
  j1.alpha = Pi / 2;
  j1.r = r1;
  j2.alpha = alpha2;
  j2.d = d2;
  j3.type = joint_type::prismatic;
  j3.alpha = Pi;
  j3.d = d3;
  return {j1, j2, j3};
}

double num(const ex& e, const GiNaC::exmap& values) {
  const ex v = e.subs(values, GiNaC::subs_options::no_pattern).evalf();
  REQUIRE(GiNaC::is_a<numeric>(v));
  return GiNaC::ex_to<numeric>(v).to_double();
}

}  // namespace

TEST_CASE("trig_reduce and the exact zero test", "[energy]") {
  GiNaC::symbol x("x"), y("y"), a("a");
  CHECK(is_identically_zero(GiNaC::pow(GiNaC::sin(x), 2) + GiNaC::pow(GiNaC::cos(x), 2) - 1));
  CHECK(is_identically_zero(GiNaC::pow(GiNaC::sin(x), 4) - GiNaC::pow(GiNaC::cos(x), 4) -
                            GiNaC::pow(GiNaC::sin(x), 2) + GiNaC::pow(GiNaC::cos(x), 2)));
  CHECK(is_identically_zero(a * (GiNaC::sqrt(ex(2)) * GiNaC::sqrt(ex(3)) - GiNaC::sqrt(ex(6)))));
  CHECK_FALSE(is_identically_zero(GiNaC::sin(x)));
  CHECK_FALSE(is_identically_zero(GiNaC::sin(x) * GiNaC::cos(y) - GiNaC::sin(y) * GiNaC::cos(x)));
  CHECK_FALSE(is_identically_zero(a * 1e-3));
}

TEST_CASE("MEPaM leg: energy functions that are constant", "[energy]") {
  GiNaC::symbol wz("wz"), r1("r1"), d2("d2"), d3("d3"), gz("gz");
  const chain_kinematics k = chain_kinematics_of(mepam_leg(0, wz, r1, d2, d3));
  const matrix g{{0}, {0}, {gz}};

  // Link 1 (revolute on the base, horizontal axis): only ZZ, MX, MY vary.
  const auto e1 = energy_functions(k, 0, g);
  for (int p : {XX, XY, XZ, YY, YZ, MZ, M}) {
    INFO("link 1 parameter " << inertial_names()[p]);
    CHECK(is_constant_on_chain(e1[p], k));
  }
  for (int p : {ZZ, MX, MY}) {
    INFO("link 1 parameter " << inertial_names()[p]);
    CHECK_FALSE(is_constant_on_chain(e1[p], k));
  }

  // Link 2: omega always along z, so XX..YZ have no effect (spec section 6).
  const auto e2 = energy_functions(k, 1, g);
  for (int p : {XX, XY, XZ, YY, YZ}) {
    INFO("link 2 parameter " << inertial_names()[p]);
    CHECK(is_constant_on_chain(e2[p], k));
  }
  for (int p : {ZZ, MX, MY, M}) {
    INFO("link 2 parameter " << inertial_names()[p]);
    CHECK_FALSE(is_constant_on_chain(e2[p], k));
  }

  // omega_2 = (qd1 + qd2) z_2: the planar 2R arm.
  CHECK(is_identically_zero(k.omega[1](2, 0) - (k.qd[0] + k.qd[1])));
}

TEST_CASE("parallel-prismatic condition omega_3 x z_3 = 0", "[energy]") {
  GiNaC::symbol wz("wz"), r1("r1"), d2("d2"), d3("d3");
  CHECK(omega_parallel_to_z(chain_kinematics_of(mepam_leg(0, wz, r1, d2, d3)), 2));
  CHECK_FALSE(omega_parallel_to_z(chain_kinematics_of(mepam_leg(Pi / 2, wz, r1, d2, d3)), 2));
  CHECK_FALSE(omega_parallel_to_z(chain_kinematics_of(mepam_leg(Pi / 3, wz, r1, d2, d3)), 2));
  // Link 2 of the alpha_2 = pi/2 variant rotates about two axes.
  CHECK_FALSE(omega_parallel_to_z(chain_kinematics_of(mepam_leg(Pi / 2, wz, r1, d2, d3)), 1));
}

// The energy functions times chi of a rigid body made of point masses must
// equal that body's kinetic + potential energy, computed here independently
// from point positions (B_T_j at q) and velocities (central differences along
// q + t qd).
TEST_CASE("energy functions equal the energy of point-mass bodies", "[energy]") {
  kk_row j1, j2, j3;
  j1.gamma = Pi / 5;
  j1.b = numeric(1, 10);
  j1.alpha = Pi / 3;
  j1.d = numeric(1, 5);
  j1.r = numeric(1, 20);
  j2.type = joint_type::prismatic;
  j2.gamma = -Pi / 4;
  j2.b = numeric(3, 100);
  j2.alpha = Pi / 4;
  j2.d = numeric(1, 10);
  j2.theta = Pi / 7;
  j3.alpha = -Pi / 2;
  j3.d = numeric(3, 10);
  j3.r = numeric(1, 10);
  const chain_kinematics k = chain_kinematics_of({j1, j2, j3});
  const double gv[3] = {0.3, -1.2, -9.81};
  const matrix g{{gv[0]}, {gv[1]}, {gv[2]}};

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> q(3), qd(3);
    for (int j = 0; j < 3; ++j) {
      q[j] = u(rng);
      qd[j] = u(rng);
    }
    auto state = [&](double t) {
      GiNaC::exmap m;
      for (int j = 0; j < 3; ++j) {
        m[k.q[j]] = q[j] + t * qd[j];
        m[k.qd[j]] = qd[j];
      }
      return m;
    };
    const GiNaC::exmap at = state(0.0);
    const double h = 1e-6;
    for (std::size_t link = 0; link < 3; ++link) {
      // Four point masses fixed in the link frame.
      std::array<double, 10> chi{};
      double energy = 0.0;
      for (int pt = 0; pt < 4; ++pt) {
        const double m = 0.5 + 0.5 * (u(rng) + 1.0);
        const double x[3] = {u(rng) * 0.2, u(rng) * 0.2, u(rng) * 0.2};
        const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        chi[XX] += m * (r2 - x[0] * x[0]);
        chi[XY] += -m * x[0] * x[1];
        chi[XZ] += -m * x[0] * x[2];
        chi[YY] += m * (r2 - x[1] * x[1]);
        chi[YZ] += -m * x[1] * x[2];
        chi[ZZ] += m * (r2 - x[2] * x[2]);
        chi[MX] += m * x[0];
        chi[MY] += m * x[1];
        chi[MZ] += m * x[2];
        chi[M] += m;
        auto position = [&](const GiNaC::exmap& s, int c) {
          const matrix& T = k.transform[link];
          return num(T(c, 0) * x[0] + T(c, 1) * x[1] + T(c, 2) * x[2] + T(c, 3), s);
        };
        double v2 = 0.0, gp = 0.0;
        for (int c = 0; c < 3; ++c) {
          const double vc = (position(state(h), c) - position(state(-h), c)) / (2 * h);
          v2 += vc * vc;
          gp += gv[c] * position(at, c);
        }
        energy += m * (v2 / 2 - gp);
      }
      const auto e = energy_functions(k, link, g);
      double from_functions = 0.0;
      for (int p = 0; p < 10; ++p) from_functions += num(e[p], at) * chi[p];
      INFO("link " << link + 1 << " trial " << trial);
      CHECK(from_functions == Approx(energy).epsilon(1e-8).margin(1e-8));
    }
  }
}

// The numeric recursion (energy_values) and the symbolic energy functions are
// two derivations of the same quantities.
TEST_CASE("energy_values agrees with the symbolic energy functions", "[energy]") {
  GiNaC::symbol a("a"), b("b"), gz("gz");
  kk_row j1, j2, j3, j4;
  j1.gamma = Pi / 3;
  j1.b = a;
  j1.alpha = Pi / 2;
  j1.r = b;
  j2.type = joint_type::prismatic;
  j2.gamma = Pi / 7;
  j2.alpha = -Pi / 3;
  j2.d = a;
  j2.theta = Pi / 5;
  j3.alpha = Pi / 4;
  j3.d = b;
  j3.r = a;
  j4.alpha = Pi / 2;
  j4.b = b;
  const std::vector<kk_row> rows{j1, j2, j3, j4};
  const chain_kinematics k = chain_kinematics_of(rows);
  const GiNaC::exmap geometry{{a, numeric(0.13)}, {b, numeric(-0.21)}, {gz, numeric(-9.81)}};
  const matrix g{{0.4}, {0}, {gz}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> q, qd;
    GiNaC::exmap at = geometry;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      q.push_back(u(rng));
      qd.push_back(u(rng));
      at[k.q[j]] = q.back();
      at[k.qd[j]] = qd.back();
    }
    const auto values = energy_values(rows, geometry, {0.4, 0, -9.81}, q, qd);
    for (std::size_t j = 0; j < rows.size(); ++j) {
      const auto e = energy_functions(k, j, g);
      for (int p = 0; p < 10; ++p) {
        INFO("link " << j + 1 << " " << inertial_names()[p]);
        CHECK(values[j][p] == Approx(num(e[p], at)).epsilon(1e-12).margin(1e-12));
      }
    }
  }
}
