// Base inertial parameters by the grouping rules: the MEPaM base set
// (mepam-model.md section 6), the RX-90 arm (section 11), a leg where the
// parallel-prismatic rule must not fire, and energy checks: the grouped
// energy equals the standard one up to a constant (so the base model is
// dynamically equivalent), and the base energy functions are independent
// modulo constants (so the set is minimal).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <random>

#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/mechanism.hpp"

using namespace pkmdyn::gen;
using namespace pkmdyn::gen::inertial;
using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::numeric;
using GiNaC::Pi;
using pkmdyn::joint_type;

namespace {

pkmdyn::angle exact_angle(long num, long den) {
  pkmdyn::angle a;
  a.value = M_PI * static_cast<double>(num) / static_cast<double>(den);
  a.exact = true;
  a.pi_num = num;
  a.pi_den = den;
  return a;
}

pkmdyn::body_description body(std::array<double, 9> J, std::array<double, 3> ms, double m) {
  pkmdyn::body_description b;
  b.J = J;
  b.ms = ms;
  b.m = m;
  return b;
}

// MEPaM with the values of mepam-model.md sections 2 and 7. `alpha2_leg1`
// (in units of pi, num/den) changes joint 2 of leg 1 for the variant tests.
pkmdyn::mechanism_description mepam(long alpha2_num = 0, long alpha2_den = 1) {
  pkmdyn::mechanism_description m;
  m.name = "mepam";
  const long gamma_num[3] = {1, 7, 11}, gamma_den[3] = {2, 6, 6};
  for (int i = 0; i < 3; ++i) {
    pkmdyn::leg_description leg;
    leg.name = std::to_string(i + 1);
    pkmdyn::joint_description j1, j2, j3;
    j1.type = joint_type::revolute;
    j1.active = true;
    j1.gamma = exact_angle(gamma_num[i], gamma_den[i]);
    j1.b = 0.11;
    j1.alpha = exact_angle(1, 2);
    j1.d = 0.0;
    j1.r = 0.167;
    j2.type = joint_type::revolute;
    j2.active = true;
    j2.d = 0.137;
    if (i == 0) j2.alpha = exact_angle(alpha2_num, alpha2_den);
    j3.type = joint_type::prismatic;
    j3.alpha = exact_angle(1, 1);
    j3.d = 0.1375;
    leg.joints = {j1, j2, j3};
    leg.bodies = {
        body({2.851e-6, 0, -0.7160e-6, 0, 196.5e-6, 0, -0.7160e-6, 0, 199.0e-6}, {0.0021, 0, -5.913e-6}, 0.0415),
        body({25.28e-6, 2.961e-6, 15.32e-6, 2.961e-6, 266.6e-6, -0.0150e-6, 15.32e-6, -0.0150e-6, 243.6e-6},
             {0.0023, 3.906e-5, -4.576e-4}, 0.0544),
        body({524.9e-6, 0, 0, 0, 524.9e-6, 0, 0, 0, 0.1970e-6}, {0, 0, -3.94e-3}, 0.0394)};
    m.legs.push_back(leg);
  }
  const double d3 = 0.052, psi = M_PI / 6;
  m.vertices = {{d3, 0, 0}, {-d3 * std::sin(psi), d3 * std::cos(psi), 0}, {-d3 * std::sin(psi), -d3 * std::cos(psi), 0}};
  m.platform = body({34.16e-6, -0.0500e-6, -0.0070e-6, -0.0500e-6, 34.10e-6, 0.0160e-6, -0.0070e-6, 0.0160e-6, 63.13e-6},
                    {3.723e-6, -6.101e-6, 33.97e-6}, 0.0809);
  m.home = std::array<double, 6>{0, 0, 0.26, 0, 0, 0};
  return m;
}

ex standard(const base_parameter_set& s, const std::string& name) {
  for (std::size_t i = 0; i < s.standard_names.size(); ++i) {
    if (s.standard_names[i] == name) return s.standard_symbols[i];
  }
  FAIL("no standard parameter " << name);
  return 0;
}

// A geometry symbol of the set, or exact 0 for a length the loader folded to 0.
ex geometry(const base_parameter_set& s, const std::string& name) {
  for (const auto& g : s.geometry) {
    if (g.symbol.get_name() == name) return g.symbol;
  }
  return 0;
}

const base_parameter& find(const base_parameter_set& s, const std::string& name) {
  for (const auto& p : s.parameters) {
    if (p.name == name) return p;
  }
  FAIL("no base parameter " << name);
  return s.parameters.front();
}

bool equal(const ex& a, const ex& b) { return (a - b).expand().is_zero(); }

// "ZZR1_1" -> "ZZ1_1": the standard parameter whose slot a base parameter takes.
std::string slot_name(const std::string& name) {
  for (const auto& p : {"XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"}) {
    const std::string prefix = p;
    if (name.compare(0, prefix.size(), prefix) == 0) {
      const std::string rest = name.substr(prefix.size());
      return prefix + (rest[0] == 'R' ? rest.substr(1) : rest);
    }
  }
  return name;
}

double to_double(const ex& e) {
  const ex v = e.evalf();
  REQUIRE(GiNaC::is_a<numeric>(v));
  return GiNaC::ex_to<numeric>(v).to_double();
}

Eigen::Matrix3d numeric_matrix(const matrix& m, const GiNaC::exmap& values) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = to_double(m(i, j).subs(values));
  }
  return out;
}

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// Numeric evaluation of a set of symbolic energy functions.
struct energy_evaluator {
  std::vector<std::array<ex, 10>> functions;  // per body
  double at(const std::vector<double>& weights, const GiNaC::exmap& state) const {
    double sum = 0.0;
    for (std::size_t b = 0; b < functions.size(); ++b) {
      for (int p = 0; p < 10; ++p) {
        const double w = weights[10 * b + p];
        if (w != 0.0) sum += w * to_double(functions[b][p].subs(state, GiNaC::subs_options::no_pattern));
      }
    }
    return sum;
  }
};

// Smallest / largest singular value of a matrix with unit-norm columns.
double column_scaled_condition(Eigen::MatrixXd A) {
  for (int c = 0; c < A.cols(); ++c) {
    const double n = A.col(c).norm();
    REQUIRE(n > 0.0);
    A.col(c) /= n;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& s = svd.singularValues();
  return s(s.size() - 1) / s(0);
}

// Serial chain checks: for random states, sum_k e_k (chi - E K chi)_k is the same
// constant (the grouping keeps the energy up to a constant), and the base
// slots' energy functions are independent modulo constants (minimality).
void check_serial_energy(const serial_chain_input& in, bool expect_minimal = true,
                         const grouping_options& options = {}) {
  const base_parameter_set set = base_parameters_serial(in, options);
  const GiNaC::exmap geo = set.geometry_map();
  const matrix g{{in.gravity[0].subs(geo)}, {in.gravity[1].subs(geo)}, {in.gravity[2].subs(geo)}};
  std::array<double, 3> gv{};
  for (int c = 0; c < 3; ++c) gv[c] = to_double(g(c, 0));
  struct state {
    std::vector<double> q, qd;
  };
  // sum_k w_k e_k(state), from the numeric recursion.
  auto energy = [&](const std::vector<double>& w, const state& x) {
    const auto e = energy_values(in.rows, geo, gv, x.q, x.qd);
    double sum = 0.0;
    for (std::size_t j = 0; j < e.size(); ++j) {
      for (int p = 0; p < 10; ++p) sum += w[10 * j + p] * e[j][p];
    }
    return sum;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> chi(set.standard_symbols.size());
  for (double& x : chi) x = u(rng);
  const std::vector<double> placed = set.placed(set.base_values(chi));
  std::vector<double> diff(chi.size());
  for (std::size_t i = 0; i < chi.size(); ++i) diff[i] = chi[i] - placed[i];

  const std::size_t n_base = set.parameters.size();
  const int n_states = static_cast<int>(n_base) + 8;
  std::vector<state> states;
  for (int s = 0; s <= n_states; ++s) {
    state x;
    for (std::size_t j = 0; j < in.rows.size(); ++j) {
      x.q.push_back(2.0 * u(rng));
      x.qd.push_back(u(rng));
    }
    states.push_back(x);
  }
  const double c0 = energy(diff, states[0]);
  for (int s = 1; s <= 4; ++s) CHECK(energy(diff, states[s]) == Approx(c0).margin(1e-10));

  // e_b(state) - e_b(state_0) for the base slots, one row per state.
  Eigen::MatrixXd A(n_states, static_cast<int>(n_base));
  for (std::size_t b = 0; b < n_base; ++b) {
    std::vector<double> w(chi.size(), 0.0);
    w[set.parameters[b].standard_index] = 1.0;
    const double e0 = energy(w, states[0]);
    for (int s = 0; s < n_states; ++s) A(s, static_cast<int>(b)) = energy(w, states[s + 1]) - e0;
  }
  const double condition = column_scaled_condition(A);
  INFO("base parameters: " << n_base << ", scaled condition " << condition);
  if (expect_minimal) CHECK(condition > 1e-8);
}

kk_row row(joint_type type, const ex& gamma, const ex& b, const ex& alpha, const ex& d, const ex& theta,
           const ex& r) {
  kk_row k;
  k.type = type;
  k.gamma = gamma;
  k.b = b;
  k.alpha = alpha;
  k.d = d;
  k.theta = theta;
  k.r = r;
  return k;
}

// A MEPaM leg as a serial chain with symbolic lengths (values of leg 1).
serial_chain_input mepam_leg_chain(const ex& alpha2) {
  GiNaC::symbol wz("b1"), r1("r1"), d2("d2"), d3("d3"), gz("g_z");
  serial_chain_input in;
  in.rows = {row(joint_type::revolute, Pi / 2, wz, Pi / 2, 0, 0, r1), row(joint_type::revolute, 0, 0, alpha2, d2, 0, 0),
             row(joint_type::prismatic, 0, 0, Pi, d3, 0, 0)};
  in.gravity = {0, 0, gz};
  in.geometry = {{wz, 0.11}, {r1, 0.167}, {d2, 0.137}, {d3, 0.1375}, {gz, -9.81}};
  return in;
}

}  // namespace

TEST_CASE("MEPaM base parameters: 28, names, expressions, values", "[base_params]") {
  const auto mech = mepam();
  const base_parameter_set set = base_parameters_by_rules(mech);

  REQUIRE(set.standard_names.size() == 100);
  CHECK(set.standard_names[0] == "XX1_1");
  CHECK(set.standard_names[15] == "ZZ2_1");
  CHECK(set.standard_names[30] == "XX1_2");
  CHECK(set.standard_names[99] == "MP");
  CHECK(standard_parameter_names(mech) == set.standard_names);

  std::vector<std::string> expected;
  for (const char* leg : {"_1", "_2", "_3"}) {
    for (const char* p : {"ZZR1", "MXR1", "MY1", "ZZR2", "MXR2", "MYR2"}) expected.push_back(std::string(p) + leg);
  }
  // All ten platform parameters are grouped ones, also XZ, YZ, MZ where b_z = 0.
  for (const char* p : {"XXRP", "XYRP", "XZRP", "YYRP", "YZRP", "ZZRP", "MXRP", "MYRP", "MZRP", "MRP"}) {
    expected.push_back(p);
  }
  std::vector<std::string> names;
  for (const auto& p : set.parameters) names.push_back(p.name);
  CHECK(names == expected);
  REQUIRE(set.parameters.size() == 28);
  CHECK(set.removed.size() + set.grouped.size() + set.parameters.size() == 100);
  CHECK(set.notes.empty());

  for (const auto& p : set.parameters) {
    INFO(p.name << " = " << p.expression_text);
    CHECK(set.standard_names.at(p.standard_index) == slot_name(p.name));
  }

  // Leg expressions (Eq. 45), symbolically.
  for (int i = 1; i <= 3; ++i) {
    const std::string l = "_" + std::to_string(i);
    auto S = [&](const std::string& n) { return standard(set, n + l); };
    const ex d1 = geometry(set, "d2" + l), d2 = geometry(set, "d3" + l);  // the spec's d_1i, d_2i
    CHECK(equal(find(set, "ZZR1" + l).symbolic_expression, S("ZZ1") + d1 * d1 * S("M2")));
    CHECK(equal(find(set, "MXR1" + l).symbolic_expression, S("MX1") + d1 * S("M2")));
    CHECK(equal(find(set, "MY1" + l).symbolic_expression, S("MY1")));
    CHECK(equal(find(set, "ZZR2" + l).symbolic_expression, S("ZZ2") + S("ZZ3") + 2 * d2 * S("MX3")));
    CHECK(equal(find(set, "MXR2" + l).symbolic_expression, S("MX2") + S("MX3")));
    CHECK(equal(find(set, "MYR2" + l).symbolic_expression, S("MY2") - S("MY3")));
    CHECK(find(set, "ZZR1" + l).expression_text == "ZZ1" + l + " + d2" + l + "^2*M2" + l);
    CHECK(find(set, "ZZR2" + l).expression_text == "ZZ2" + l + " + ZZ3" + l + " + 2*d3" + l + "*MX3" + l);
    CHECK(find(set, "MYR2" + l).expression_text == "MY2" + l + " - MY3" + l);
    CHECK(find(set, "ZZR1" + l).rule == "revolute 2");
    CHECK(find(set, "MY1" + l).rule == "kept");
    CHECK(find(set, "ZZR2" + l).rule == "prismatic 3, parallel prismatic 3");
    CHECK(find(set, "MXR2" + l).rule == "parallel prismatic 3");
    // Numeric geometry: d2 = 0.137.
    CHECK(to_double(find(set, "ZZR1" + l).expression.coeff(GiNaC::ex_to<GiNaC::symbol>(S("M2")), 1)) ==
          Approx(0.137 * 0.137).epsilon(1e-14));
  }

  // Platform (Appendix C), symbolically with the vertex symbols.
  auto P = [&](const std::string& n) { return standard(set, n + "P"); };
  ex xx = P("XX"), xy = P("XY"), xz = P("XZ"), yy = P("YY"), yz = P("YZ"), zz = P("ZZ"), mx = P("MX"), my = P("MY"),
     mz = P("MZ"), mm = P("M");
  for (int i = 1; i <= 3; ++i) {
    const std::string l = "_" + std::to_string(i);
    const ex bx = geometry(set, "bx" + l), by = geometry(set, "by" + l), bz = geometry(set, "bz" + l);
    const ex m3 = standard(set, "M3" + l);
    xx += (by * by + bz * bz) * m3;
    xy -= bx * by * m3;
    xz -= bx * bz * m3;
    yy += (bx * bx + bz * bz) * m3;
    yz -= by * bz * m3;
    zz += (bx * bx + by * by) * m3;
    mx += bx * m3;
    my += by * m3;
    mz += bz * m3;
    mm += m3;
  }
  CHECK(equal(find(set, "XXRP").symbolic_expression, xx));
  CHECK(equal(find(set, "XYRP").symbolic_expression, xy));
  CHECK(equal(find(set, "XZRP").symbolic_expression, xz));
  CHECK(equal(find(set, "YYRP").symbolic_expression, yy));
  CHECK(equal(find(set, "YZRP").symbolic_expression, yz));
  CHECK(equal(find(set, "ZZRP").symbolic_expression, zz));
  CHECK(equal(find(set, "MXRP").symbolic_expression, mx));
  CHECK(equal(find(set, "MYRP").symbolic_expression, my));
  CHECK(equal(find(set, "MZRP").symbolic_expression, mz));
  CHECK(equal(find(set, "MRP").symbolic_expression, mm));
  CHECK(find(set, "MRP").expression_text == "MP + M3_1 + M3_2 + M3_3");
  CHECK(find(set, "MRP").rule == "closed loop");
  CHECK(find(set, "XZRP").rule == "closed loop");
  CHECK(find(set, "XZRP").expression_text == "XZP");

  // Values from Table 2.
  const double yv = 0.052 * std::cos(M_PI / 6);
  std::map<std::string, double> values{
      {"ZZR1_1", 199.0e-6 + 0.137 * 0.137 * 0.0544}, {"MXR1_1", 0.0021 + 0.137 * 0.0544}, {"MY1_1", 0.0},
      {"ZZR2_1", 243.6e-6 + 0.1970e-6}, {"MXR2_1", 0.0023}, {"MYR2_1", 3.906e-5},
      {"XXRP", 34.16e-6 + 2 * yv * yv * 0.0394}, {"XZRP", -0.0070e-6},
      {"YYRP", 34.10e-6 + (0.052 * 0.052 + 2 * 0.026 * 0.026) * 0.0394},
      {"ZZRP", 63.13e-6 + 3 * 0.052 * 0.052 * 0.0394}, {"MXRP", 3.723e-6}, {"MYRP", -6.101e-6},
      {"MZRP", 33.97e-6}, {"MRP", 0.0809 + 3 * 0.0394}};
  for (const auto& [name, v] : values) {
    INFO(name);
    CHECK(find(set, name).value == Approx(v).epsilon(1e-12).margin(1e-15));
  }
  CHECK(find(set, "XYRP").value == Approx(-0.0500e-6).margin(1e-15));

  // grouping K: chi_b = K chi for the config's values; E K chi puts them in their slots.
  const std::vector<double> chi_b = set.base_values(set.standard_values);
  const std::vector<double> placed = set.placed(chi_b);
  for (std::size_t b = 0; b < set.parameters.size(); ++b) {
    CHECK(chi_b[b] == Approx(set.parameters[b].value).margin(1e-18));
    CHECK(placed[set.parameters[b].standard_index] == chi_b[b]);
  }
  const GiNaC::exmap placement = set.placement_map();
  CHECK(placement.at(standard(set, "ZZ1_1")) == set.base_symbols[0]);
  CHECK(placement.at(standard(set, "XX1_1")).is_zero());

  // Fates of a few standard parameters.
  auto fate = [&](const std::string& n) {
    for (std::size_t i = 0; i < set.standard_names.size(); ++i) {
      if (set.standard_names[i] == n) return set.standard_fate[i];
    }
    return std::string("?");
  };
  CHECK(fate("ZZ1_2") == "base");
  CHECK(fate("XX2_1") == "no effect (constant energy)");
  CHECK(fate("M1_1") == "no effect (base revolute 1)");
  CHECK(fate("MZ3_1") == "no effect (parallel prismatic 3)");
  CHECK(fate("M2_1") == "grouped (revolute 2)");
  CHECK(fate("M3_3") == "grouped (closed loop)");
  CHECK(fate("ZZ3_1") == "grouped (prismatic 3)");
  CHECK(fate("MX3_1") == "grouped (parallel prismatic 3)");

  // Deterministic output.
  const base_parameter_set again = base_parameters_by_rules(mech);
  for (std::size_t b = 0; b < set.parameters.size(); ++b) {
    CHECK(again.parameters[b].expression_text == set.parameters[b].expression_text);
  }
}

TEST_CASE("MEPaM: the grouped energy equals the standard one on loop-consistent states", "[base_params]") {
  const auto mech = mepam();
  const base_parameter_set set = base_parameters_by_rules(mech);
  const GiNaC::exmap geo = set.geometry_map();
  const matrix g{{0}, {0}, {mech.gravity[2]}};

  // Leg kinematics with the set's geometry, numeric.
  std::vector<chain_kinematics> legs;
  energy_evaluator ev;
  std::vector<Eigen::Matrix3d> R01;
  std::vector<Eigen::Vector3d> P01;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& jd = mech.legs[i].joints;
    std::vector<kk_row> rows;
    for (const auto& j : jd) {
      kk_row r;
      r.type = j.type;
      r.gamma = Pi * numeric(j.gamma.pi_num, j.gamma.pi_den);
      r.alpha = Pi * numeric(j.alpha.pi_num, j.alpha.pi_den);
      r.b = j.b;
      r.d = j.d;
      r.r = j.type == joint_type::revolute ? ex(j.r) : ex(0);
      rows.push_back(r);
    }
    legs.push_back(chain_kinematics_of(rows, "_" + std::to_string(i + 1)));
    for (std::size_t j = 0; j < 3; ++j) ev.functions.push_back(energy_functions(legs.back(), j, g));
    matrix R(3, 3), P(3, 1);
    kk_rotation_origin(rows[0], 0, R, P);
    R01.push_back(numeric_matrix(R, {}));
    P01.emplace_back(to_double(P(0, 0)), to_double(P(1, 0)), to_double(P(2, 0)));
  }
  // Platform: numeric pose and twist enter through symbols.
  matrix T(4, 4), vP(3, 1), wP(3, 1);
  std::vector<GiNaC::symbol> ts, vs, ws;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      ts.emplace_back("T" + std::to_string(r) + std::to_string(c));
      T(r, c) = ts.back();
    }
    vs.emplace_back("v" + std::to_string(r));
    ws.emplace_back("w" + std::to_string(r));
    vP(r, 0) = vs.back();
    wP(r, 0) = ws.back();
  }
  T(3, 3) = 1;
  ev.functions.push_back(energy_functions(T, vP, wP, g));

  auto Q_of = [](const Eigen::Vector3d& a) { return Eigen::Matrix3d(rz(a[0]) * ry(a[1]) * rx(a[2])); };
  // Leg IGM (mepam-model.md section 2), elbow +1.
  auto igm = [&](std::size_t i, const Eigen::Vector3d& vertex) {
    const Eigen::Vector3d x1 = R01[i].transpose() * (vertex - P01[i]);
    const double d1 = mech.legs[i].joints[1].d, d2 = mech.legs[i].joints[2].d;
    const double cb = (x1.x() * x1.x() + x1.y() * x1.y() - d1 * d1 - d2 * d2) / (2 * d1 * d2);
    REQUIRE(std::fabs(cb) < 1.0);
    const double bb = std::acos(cb);
    const double ba = std::atan2(x1.y(), x1.x()) - std::atan2(d2 * std::sin(bb), d1 + d2 * std::cos(bb));
    return Eigen::Vector3d(ba, bb, -x1.z());
  };

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  // State from a platform motion p0 + t v0, angles a0 + t ad0, at t = 0.
  auto state_of = [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
                      const Eigen::Vector3d& ad0) {
    GiNaC::exmap m;
    const Eigen::Matrix3d Q = Q_of(a0);
    const Eigen::Matrix3d Qd = (Q_of(a0 + h * ad0) - Q_of(a0 - h * ad0)) / (2 * h);
    const Eigen::Matrix3d W = Qd * Q.transpose();
    const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
    const Eigen::Vector3d v_body = Q.transpose() * v0, w_body = Q.transpose() * w;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[ts[4 * r + c]] = Q(r, c);
      m[ts[4 * r + 3]] = p0[r];
      m[vs[r]] = v_body[r];
      m[ws[r]] = w_body[r];
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const Eigen::Vector3d b(mech.vertices[i][0], mech.vertices[i][1], mech.vertices[i][2]);
      const Eigen::Vector3d q = igm(i, p0 + Q * b);
      const Eigen::Vector3d qp = igm(i, p0 + h * v0 + Q_of(a0 + h * ad0) * b);
      const Eigen::Vector3d qm = igm(i, p0 - h * v0 + Q_of(a0 - h * ad0) * b);
      for (int j = 0; j < 3; ++j) {
        m[legs[i].q[j]] = q[j];
        m[legs[i].qd[j]] = (qp[j] - qm[j]) / (2 * h);
      }
      // The IGM puts frame 3's origin on the vertex.
      const matrix& T3 = legs[i].transform[2];
      for (int r = 0; r < 3; ++r) REQUIRE(to_double(T3(r, 3).subs(m)) == Approx((p0 + Q * b)[r]).margin(1e-12));
    }
    return m;
  };
  std::vector<GiNaC::exmap> states;
  for (int s = 0; s < 40; ++s) {
    const Eigen::Vector3d p0(0.02 * u(rng), 0.02 * u(rng), 0.26 + 0.03 * u(rng));
    const Eigen::Vector3d a0(0.3 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    states.push_back(state_of(p0, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2, a0,
                              Eigen::Vector3d(u(rng), u(rng), u(rng))));
  }

  std::vector<double> chi(100);
  for (double& x : chi) x = u(rng);
  const std::vector<double> placed = set.placed(set.base_values(chi));
  std::vector<double> diff(100);
  for (std::size_t i = 0; i < 100; ++i) diff[i] = chi[i] - placed[i];
  const double c0 = ev.at(diff, states[0]);
  for (int s = 1; s < 6; ++s) CHECK(ev.at(diff, states[s]) == Approx(c0).margin(1e-8));

  // Minimality: the 28 base energy functions are independent modulo constants.
  Eigen::MatrixXd A(static_cast<int>(states.size()) - 1, 28);
  for (std::size_t b = 0; b < 28; ++b) {
    std::vector<double> w(100, 0.0);
    w[set.parameters[b].standard_index] = 1.0;
    const double e0 = ev.at(w, states[0]);
    for (std::size_t s = 1; s < states.size(); ++s) A(static_cast<int>(s) - 1, static_cast<int>(b)) = ev.at(w, states[s]) - e0;
  }
  const double condition = column_scaled_condition(A);
  INFO("scaled condition " << condition);
  CHECK(condition > 1e-8);
}

TEST_CASE("MEPaM leg as a serial chain: energy identity and minimality", "[base_params]") {
  serial_chain_input in = mepam_leg_chain(0);
  const base_parameter_set set = base_parameters_serial(in);
  std::vector<std::string> names;
  for (const auto& p : set.parameters) names.push_back(p.name);
  CHECK(names == std::vector<std::string>{"ZZR1", "MXR1", "MY1", "ZZR2", "MXR2", "MYR2", "M3"});
  check_serial_energy(in);
}

TEST_CASE("alpha_2 != 0: the parallel-prismatic rule does not fire", "[base_params]") {
  for (const ex& alpha2 : {ex(Pi / 2), ex(Pi / 3)}) {
    INFO("alpha_2 = " << alpha2);
    serial_chain_input in = mepam_leg_chain(alpha2);
    const base_parameter_set set = base_parameters_serial(in);
    for (const auto& p : set.parameters) {
      INFO(p.name << ": " << p.rule);
      CHECK(p.rule.find("parallel prismatic") == std::string::npos);
    }
    for (const auto& f : set.standard_fate) CHECK(f.find("parallel prismatic") == std::string::npos);
    std::vector<std::string> names;
    for (const auto& p : set.parameters) names.push_back(p.name);
    for (const char* n : {"MX3", "MY3", "MZ3", "M3"}) {
      INFO(n);
      CHECK(std::find(names.begin(), names.end(), n) != names.end());
    }
    REQUIRE(set.notes.size() == 1);
    CHECK(set.notes[0].find("parallel-prismatic rule does not apply") != std::string::npos);
    check_serial_energy(in);
  }

  // In the mechanism: leg 1 changed, legs 2 and 3 still MEPaM's.
  const base_parameter_set set = base_parameters_by_rules(mepam(1, 2));
  for (const auto& p : set.parameters) {
    if (p.name.size() > 2 && p.name.substr(p.name.size() - 2) == "_1") {
      INFO(p.name << ": " << p.rule);
      CHECK(p.rule.find("parallel prismatic") == std::string::npos);
    }
  }
  CHECK(find(set, "MX3_1").rule == "kept");
  CHECK(find(set, "MZ3_1").rule == "kept");
  CHECK(find(set, "MYR2_2").rule == "parallel prismatic 3");
  CHECK(find(set, "MRP").expression_text == "MP + M3_1 + M3_2 + M3_3");
}

TEST_CASE("RX-90: 36 base parameters and the published groupings", "[base_params]") {
  GiNaC::symbol D3("D3"), RL4("RL4"), gz("g");
  serial_chain_input in;
  const auto R = joint_type::revolute;
  in.rows = {row(R, 0, 0, 0, 0, 0, 0),       row(R, 0, 0, Pi / 2, 0, 0, 0),  row(R, 0, 0, 0, D3, 0, 0),
             row(R, 0, 0, -Pi / 2, 0, 0, RL4), row(R, 0, 0, Pi / 2, 0, 0, 0), row(R, 0, 0, -Pi / 2, 0, 0, 0)};
  in.gravity = {0, 0, gz};
  in.geometry = {{D3, 0.45}, {RL4, 0.45}, {gz, -9.81}};
  const base_parameter_set set = base_parameters_serial(in);

  std::vector<std::string> names;
  for (const auto& p : set.parameters) names.push_back(p.name);
  const std::vector<std::string> expected{
      "ZZR1",                                                           //
      "XXR2", "XY2", "XZR2", "YZ2", "ZZR2", "MXR2", "MY2",              //
      "XXR3", "XY3", "XZ3",  "YZ3", "ZZR3", "MX3",  "MYR3",             //
      "XXR4", "XY4", "XZ4",  "YZ4", "ZZR4", "MX4",  "MYR4",             //
      "XXR5", "XY5", "XZ5",  "YZ5", "ZZR5", "MX5",  "MYR5",             //
      "XXR6", "XY6", "XZ6",  "YZ6", "ZZ6",  "MX6",  "MY6"};
  CHECK(names == expected);
  CHECK(set.parameters.size() == 36);

  auto S = [&](const std::string& n) { return standard(set, n); };
  const ex MR3 = S("M3") + S("M4") + S("M5") + S("M6"), MR4 = S("M4") + S("M5") + S("M6");
  auto E = [&](const std::string& n) { return find(set, n).symbolic_expression; };
  CHECK(equal(E("XXR6"), S("XX6") - S("YY6")));
  CHECK(equal(E("XXR5"), S("XX5") - S("YY5") + S("YY6")));
  CHECK(equal(E("ZZR5"), S("ZZ5") + S("YY6")));
  CHECK(equal(E("MYR5"), S("MY5") + S("MZ6")));
  CHECK(equal(E("MYR4"), S("MY4") - S("MZ5")));
  CHECK(equal(E("XXR3"), S("XX3") - S("YY3") + S("YY4") + 2 * RL4 * S("MZ4") + RL4 * RL4 * MR4));
  CHECK(equal(E("MYR3"), S("MY3") + S("MZ4") + RL4 * MR4));
  CHECK(equal(E("MXR2"), S("MX2") + D3 * MR3));
  CHECK(equal(E("XZR2"), S("XZ2") - D3 * S("MZ3")));
  CHECK(equal(E("ZZR2"), S("ZZ2") + D3 * D3 * MR3));
  CHECK(equal(E("ZZR1"), S("ZZ1") + S("YY2") + S("YY3") + D3 * D3 * MR3));
  CHECK(find(set, "ZZR1").expression_text == "ZZ1 + YY2 + YY3 + D3^2*M3 + D3^2*M4 + D3^2*M5 + D3^2*M6");
  // Link 4 receives YYR5 through s(alpha_5)^2 = 1.
  CHECK(equal(E("ZZR4"), S("ZZ4") + S("YY5")));  // YYR5 = YY5: c(alpha_6) = 0
  check_serial_energy(in);
}

TEST_CASE("general chains (gamma, b != 0, mixed joints): energy identity and minimality", "[base_params]") {
  const auto R = joint_type::revolute, P = joint_type::prismatic;
  GiNaC::symbol a("a"), b("b"), c("c"), d("d"), gx("g_x"), gz("g_z");
  std::vector<std::vector<kk_row>> chains{
      // R on the base, then a prismatic joint with gamma, b != 0 and a revolute one.
      {row(R, Pi / 5, a, Pi / 3, b, 0, c), row(P, -Pi / 4, b, Pi / 4, d, Pi / 7, 0),
       row(R, Pi / 6, c, -Pi / 2, a, 0, d)},
      // P R R, all joints with offsets.
      {row(P, 0, 0, Pi / 2, a, Pi / 3, 0), row(R, Pi / 3, b, Pi / 2, c, 0, d), row(R, Pi / 2, a, 0, d, 0, b)},
      // R R P with the prismatic axis parallel, joint 2 with gamma, b != 0.
      {row(R, Pi / 2, a, Pi / 2, 0, 0, b), row(R, Pi / 4, c, 0, d, 0, 0), row(P, 0, 0, Pi, b, Pi / 6, 0)},
      // R P P, both prismatic axes parallel to the revolute one.
      {row(R, 0, 0, 0, 0, 0, 0), row(P, 0, 0, 0, a, Pi / 5, 0), row(P, Pi / 3, b, Pi, c, Pi / 2, 0)},
  };
  int n = 0;
  for (const auto& rows : chains) {
    INFO("chain " << n++);
    serial_chain_input in;
    in.rows = rows;
    in.gravity = {gx, 0, gz};
    in.geometry = {{a, 0.11}, {b, 0.23}, {c, 0.07}, {d, 0.19}, {gx, 1.3}, {gz, -9.81}};
    check_serial_energy(in);  // rules + numeric completion: equivalent and minimal
    grouping_options rules_only;
    rules_only.numeric_completion = false;
    check_serial_energy(in, n == 1 ? false : true, rules_only);  // the rules alone: equivalent
    const base_parameter_set with = base_parameters_serial(in), without = base_parameters_serial(in, rules_only);
    INFO("base parameters: " << with.parameters.size() << " (rules only: " << without.parameters.size() << ")");
    for (const auto& p : without.parameters) CHECK(p.rule.find("numeric") == std::string::npos);
    if (n == 1) {
      // Link 2 turns about the fixed axis z_1 while sliding along z_2 (not
      // parallel): one combination of its first moments is left to the numeric step.
      CHECK(without.parameters.size() == 14);
      CHECK(with.parameters.size() == 13);
      CHECK(with.notes.back().find("grouped numerically") != std::string::npos);
    } else {
      CHECK(with.parameters.size() == without.parameters.size());
    }
  }
}

TEST_CASE("configs/mepam.yaml gives the same base set", "[base_params]") {
  const base_parameter_set from_yaml = base_parameters_by_rules(load_mechanism("configs/mepam.yaml"));
  const base_parameter_set in_code = base_parameters_by_rules(mepam());
  REQUIRE(from_yaml.parameters.size() == 28);
  for (std::size_t b = 0; b < 28; ++b) {
    const auto &y = from_yaml.parameters[b], &c = in_code.parameters[b];
    INFO(y.name << " = " << y.expression_text);
    CHECK(y.name == c.name);
    CHECK(y.standard_index == c.standard_index);
    CHECK(y.expression_text == c.expression_text);
    CHECK(y.rule == c.rule);
    CHECK(y.value == Approx(c.value).epsilon(1e-12).margin(1e-15));
    for (std::size_t k = 0; k < 100; ++k) CHECK(from_yaml.grouping[b][k] == Approx(in_code.grouping[b][k]).margin(1e-15));
  }
  CHECK(from_yaml.notes.empty());
}

// With gamma = b = 0 the frame transfer is exactly the spec's formulas
// (section 6), here with symbolic alpha, theta, d, r.
TEST_CASE("the frame transfer reproduces the spec's revolute and prismatic formulas", "[base_params]") {
  GiNaC::symbol a1("a1"), a2("a2"), a3("a3"), th("th"), d("d"), r("r"), gz("g_z");
  const auto R = joint_type::revolute;
  grouping_options rules_only;
  rules_only.numeric_completion = false;
  auto same = [](const ex& x, const ex& y) { return is_identically_zero(x - y); };
  const ex c = GiNaC::cos(a3), s = GiNaC::sin(a3);

  SECTION("revolute joint 3 into link 2") {
    serial_chain_input in;
    in.rows = {row(R, 0, 0, 0, 0, 0, 0), row(R, 0, 0, a2, 0, 0, 0), row(R, 0, 0, a3, d, 0, r)};
    in.gravity = {0, 0, gz};
    in.geometry = {{a2, 0.4}, {a3, 0.7}, {d, 0.2}, {r, 0.1}, {gz, -9.81}};
    const base_parameter_set set = base_parameters_serial(in, rules_only);
    auto S = [&](const std::string& n) { return standard(set, n); };
    auto E = [&](const std::string& n) { return find(set, n).symbolic_expression; };
    const ex YY = S("YY3"), MZ = S("MZ3"), Mm = S("M3");
    CHECK(same(E("XXR3"), S("XX3") - YY));
    CHECK(same(E("XYR2"), S("XY2") + d * s * MZ + d * r * s * Mm));
    CHECK(same(E("XZR2"), S("XZ2") - d * c * MZ - d * r * c * Mm));
    CHECK(same(E("YZR2"), S("YZ2") + c * s * (YY + 2 * r * MZ + r * r * Mm)));
    CHECK(same(E("ZZR2"), S("ZZ2") + s * s * YY + 2 * r * s * s * MZ + (d * d + r * r * s * s) * Mm));
    CHECK(same(E("MXR2"), S("MX2") + d * Mm));
    CHECK(same(E("MYR2"), S("MY2") - s * MZ - r * s * Mm));
    // XXR2 = XXR2' - YYR2' with the primed values after joint 3's rule.
    const ex XXR2 = S("XX2") + YY + 2 * r * MZ + r * r * Mm;
    const ex YYR2 = S("YY2") + c * c * YY + 2 * r * c * c * MZ + (d * d + r * r * c * c) * Mm;
    CHECK(same(E("XXR2"), XXR2 - YYR2));
    check_serial_energy(in, true, rules_only);
  }

  SECTION("prismatic joint 3 into link 2") {
    serial_chain_input in;
    in.rows = {row(R, 0, 0, 0, 0, 0, 0), row(R, 0, 0, a2, 0, 0, 0),
               row(joint_type::prismatic, 0, 0, a3, d, th, 0)};
    in.gravity = {0, 0, gz};
    in.geometry = {{a2, 0.4}, {a3, 0.7}, {th, 0.3}, {d, 0.2}, {gz, -9.81}};
    const base_parameter_set set = base_parameters_serial(in, rules_only);
    auto S = [&](const std::string& n) { return standard(set, n); };
    auto E = [&](const std::string& n) { return find(set, n).symbolic_expression; };
    const ex ct = GiNaC::cos(th), st = GiNaC::sin(th);
    const ex XX = S("XX3"), XY = S("XY3"), XZ = S("XZ3"), YY = S("YY3"), YZ = S("YZ3"), ZZ = S("ZZ3");
    const ex xx = S("XX2") + ct * ct * XX - 2 * ct * st * XY + st * st * YY;
    const ex yy = S("YY2") + st * st * c * c * XX + 2 * ct * st * c * c * XY - 2 * st * c * s * XZ + ct * ct * c * c * YY -
                  2 * ct * c * s * YZ + s * s * ZZ;
    CHECK(same(E("XYR2"), S("XY2") + ct * st * c * XX + (ct * ct - st * st) * c * XY - ct * s * XZ - ct * st * c * YY +
                              st * s * YZ));
    CHECK(same(E("XZR2"), S("XZ2") + ct * st * s * XX + (ct * ct - st * st) * s * XY + ct * c * XZ - ct * st * s * YY -
                              st * c * YZ));
    CHECK(same(E("YZR2"), S("YZ2") + st * st * c * s * XX + 2 * ct * st * c * s * XY + st * (c * c - s * s) * XZ +
                              ct * ct * c * s * YY + ct * (c * c - s * s) * YZ - c * s * ZZ));
    CHECK(same(E("ZZR2"), S("ZZ2") + st * st * s * s * XX + 2 * ct * st * s * s * XY + 2 * st * c * s * XZ +
                              ct * ct * s * s * YY + 2 * ct * c * s * YZ + c * c * ZZ));
    CHECK(same(E("XXR2"), xx - yy));  // then joint 2's revolute rule
    for (const char* n : {"MX3", "MY3", "MZ3", "M3"}) CHECK(find(set, n).rule == "kept");
    check_serial_energy(in, true, rules_only);
  }
}

TEST_CASE("mechanism input: inexact angles become symbols, bad descriptions are refused", "[base_params]") {
  auto mech = mepam();
  mech.legs[0].joints[1].alpha.value = 0.3;  // not a multiple of pi/2
  mech.legs[0].joints[1].alpha.exact = false;
  const base_parameter_set set = base_parameters_by_rules(mech);
  bool found = false;
  for (const auto& g : set.geometry) found = found || (g.symbol.get_name() == "alpha2_1" && g.value == 0.3);
  CHECK(found);
  int leg1 = 0;
  for (const auto& p : set.parameters) leg1 += p.name.size() > 2 && p.name.substr(p.name.size() - 2) == "_1";
  CHECK(leg1 == 13);  // as the alpha_2 = pi/3 chain, less M3 (grouped into the platform)
  CHECK(set.parameters.size() == 13 + 12 + 10);
  CHECK(find(set, "MYR1_1").expression_text == "MY1_1 - sin(alpha2_1)*MZ2_1");

  auto bad = mepam();
  bad.vertices.pop_back();
  CHECK_THROWS_AS(base_parameters_by_rules(bad), pkmdyn::input_error);
}
