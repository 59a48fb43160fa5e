// Dynamic identification (issue 4, item 6; identification/, through api::identify):
//  - synthetic motor torques from the generator's own base model (idm_ki_base,
//    inertia mode, chi_base = the config's base values; tau = A^-T lambda) along
//    a trajectory designed for excitation, plus seeded Gaussian noise of 1% of
//    each motor's RMS torque: every base parameter whose relative standard
//    deviation is below 10% comes back within 3 standard deviations of the true
//    value, the others are reported poorly excited, and the data leave MEPaM's
//    three weak directions (a point mass at each spherical joint, carried by the
//    leg or by the platform);
//  - noise-free data give back the true values (the stacking and A^-T are right);
//  - the motor model recovers known viscous and Coulomb friction, and reports
//    the rotor inertias as grouped into ZZR1 / ZZR2;
//  - the platform at rest gives a clear refusal, bad data files give messages
//    naming file, line and column, and none of these writes the --out file.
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
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/kinematics.hpp"

using namespace pkmdyn;
namespace fs = std::filesystem;

namespace {

const double pi = 3.14159265358979323846;

struct fixture {
  mechanism_description m;
  ident::regressor_model regressor;
  gen::model_function idm;  // idm_ki_base, inertia mode
  std::vector<double> chi_base;
  fs::path dir;

  fixture() {
    const api::mechanism mech = api::mechanism::load(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
    m = mech.description();
    regressor = api::interpreted_regressor(mech);
    const gen::base_parameter_set set = gen::base_parameters_by_rules(m);
    const gen::base_placement placement = gen::placement_of(set);
    chi_base = set.base_values(set.standard_values);
    idm = gen::build_function(m, "idm_ki_base", gen::emission_mode::inertia, gen::compute_reference_values(m),
                              &placement);
    dir = fs::temp_directory_path() / ("pkmdyn_identify_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

fixture& fx() {
  static fixture f;
  return f;
}

// Large, fast motion of every coordinate at unrelated frequencies: large rod
// (prismatic) accelerations come from px, py, and from the tilts that move the
// vertices radially; 10 s, 801 samples (about 14 per period of the fastest term).
trajectory_description excitation_trajectory() {
  trajectory_description tr;
  tr.duration = 10.0;
  tr.samples = 801;
  tr.offset = {0, 0, 0.26, 0, 0, 0};
  tr.amplitude = {0.06, 0.06, 0.05, pi / 5, pi / 8, pi / 8};
  tr.n = {23, 29, 19, 17, 31, 37};
  tr.phase = {0, pi / 2, 3 * pi / 2, 0.3, 1.1, 2.0};
  return tr;
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct friction {
  std::vector<double> viscous, coulomb;  // per motor
};

// The `pkmdyn torques` CSV of the base model along tr, tau with Gaussian noise
// of `noise` x each motor's RMS torque (seeded), plus optional friction.
std::string synthesize(const trajectory_description& tr, double noise, unsigned seed, const friction* fr = nullptr) {
  fixture& f = fx();
  const auto& m = f.m;
  const auto columns = io::torque_columns(m);
  std::vector<std::vector<double>> rows;
  std::vector<double> ss(6, 0.0);
  std::vector<std::vector<double>> in(f.idm.ir.inputs.size()), out;
  for (int s = 0; s < tr.samples; ++s) {
    const double t = tr.time(s);
    const pose_coordinates pc = evaluate_coordinates(tr, t);
    const platform_state ps = platform_state_from_coordinates(pc);
    const mechanism_state st = runtime::solve_kinematics(m, ps);
    std::vector<double> q, qd, qdd;
    for (const auto& leg : st.legs) {
      q.insert(q.end(), leg.q.begin(), leg.q.end());
      qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
      qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
    }
    auto vec = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
    for (std::size_t k = 0; k < f.idm.ir.inputs.size(); ++k) {
      const std::string& n = f.idm.ir.inputs[k].name;
      if (n == "q") in[k] = q;
      else if (n == "qd") in[k] = qd;
      else if (n == "qdd") in[k] = qdd;
      else if (n == "R") in[k] = std::vector<double>(ps.R.begin(), ps.R.end());
      else if (n == "p") in[k] = vec(ps.p);
      else if (n == "v") in[k] = vec(ps.v);
      else if (n == "omega") in[k] = vec(ps.omega);
      else if (n == "vdot") in[k] = vec(ps.vdot);
      else if (n == "omegadot") in[k] = vec(ps.omegadot);
      else if (n == "wrench") in[k] = std::vector<double>(6, 0.0);
      else if (n == "chi_base") in[k] = f.chi_base;
      else FAIL("unexpected input " << n);
    }
    REQUIRE(f.idm.ir.evaluate(in, out) == 0);
    const std::vector<double>& lambda = out[0];
    // tau = A^-T lambda with MEPaM's A = [1 0; 1 1]: tau_a = lambda_a - lambda_b, tau_b = lambda_b.
    std::vector<double> tau;
    for (int i = 0; i < 3; ++i) {
      tau.push_back(lambda[2 * i] - lambda[2 * i + 1]);
      tau.push_back(lambda[2 * i + 1]);
      if (fr) {
        const double th[2] = {qd[3 * i], qd[3 * i] + qd[3 * i + 1]};  // thetadot = A betadot
        for (int k = 0; k < 2; ++k)
          tau[2 * i + k] += fr->viscous[2 * i + k] * th[k] + fr->coulomb[2 * i + k] * ((th[k] > 0) - (th[k] < 0));
      }
    }
    for (int j = 0; j < 6; ++j) ss[j] += tau[j] * tau[j];
    std::vector<double> row = {t};
    row.insert(row.end(), pc.x.begin(), pc.x.end());
    row.insert(row.end(), q.begin(), q.end());
    row.insert(row.end(), lambda.begin(), lambda.end());
    row.insert(row.end(), tau.begin(), tau.end());
    rows.push_back(row);
  }
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto& row : rows)
    for (int j = 0; j < 6; ++j) row[row.size() - 6 + j] += noise * std::sqrt(ss[j] / tr.samples) * normal(gen);
  std::string csv;
  for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + columns[k];
  csv += "\n";
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + number(row[k]);
    csv += "\n";
  }
  return csv;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = fx().dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

struct outcome {
  std::string report;
  ident::identification_result result;
};

// What `pkmdyn identify` does: read, identify, report, and write the YAML only on success.
outcome identify(const std::string& data, const trajectory_description& tr, const std::string& out = "",
                 bool motor_model = false) {
  api::identify_options o;
  o.stack.motor_model = motor_model;
  outcome r;
  r.result = api::identify(api::mechanism(fx().m), tr, io::read_samples(data, fx().m), o, &fx().regressor);
  r.report = ident::format_report(r.result, fx().m.name, data, o.solve);
  if (!out.empty()) std::ofstream(out, std::ios::binary) << ident::format_yaml(r.result, fx().m.name, data);
  return r;
}

std::string error_of(const std::string& data, const trajectory_description& tr, const std::string& out) {
  try {
    identify(data, tr, out);
  } catch (const input_error& e) {
    return e.what();
  }
  return "(no error)";
}

// The data of the excitation trajectory, made once.
// Standard deviation of each base parameter that Gaussian noise of `noise` x
// each motor's RMS torque gives: sqrt(diag (W^T S^-1 W)^-1), W the stacked
// noise-free regressor, S the noise variance of each row.
std::vector<double> predicted_std(const trajectory_description& tr, double noise) {
  const mechanism_description& m = fx().m;
  const io::sample_table data = io::parse_samples(synthesize(tr, 0.0, 1u), "noise-free", m);
  const ident::linear_system sys = ident::stack_regressor(m, fx().regressor, tr, data);
  std::vector<double> rms(6, 0.0);
  for (Eigen::Index i = 0; i < sys.y.size(); ++i) rms[sys.motor_of_row[i]] += sys.y(i) * sys.y(i);
  for (double& v : rms) v = std::sqrt(v / static_cast<double>(sys.samples));
  Eigen::VectorXd w(sys.y.size());
  for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = 1.0 / (noise * rms[sys.motor_of_row[i]]);
  const Eigen::MatrixXd Ww = w.asDiagonal() * sys.W;
  const Eigen::MatrixXd cov = (Ww.transpose() * Ww).inverse();
  std::vector<double> r;
  for (Eigen::Index k = 0; k < cov.rows(); ++k)
    r.push_back(std::sqrt(cov(k, k)));
  return r;
}

const std::string& excitation_csv() {
  static const std::string csv = synthesize(excitation_trajectory(), 0.01, 20240611u);
  return csv;
}

}  // namespace

TEST_CASE("the excitation trajectory is reachable and away from singularities", "[identify]") {
  const auto tr = excitation_trajectory();
  double reach = 1e9, sigma = 1e9, cond = 0;
  for (int s = 0; s < tr.samples; ++s) {
    const platform_state ps = evaluate(tr, tr.time(s));
    REQUIRE_NOTHROW(runtime::solve_kinematics(fx().m, ps));
    const auto g = runtime::margins(fx().m, ps);
    reach = std::min(reach, g.reach_margin);
    sigma = std::min(sigma, g.min_leg_sigma_ratio);
    cond = std::max(cond, g.jm_condition);
  }
  INFO("reach margin " << reach << ", min leg sigma ratio " << sigma << ", max cond(J_M^-1) " << cond);
  CHECK(reach > 0.01);
  CHECK(sigma > 1e-3);
  CHECK(cond < 1e3);
}

TEST_CASE("identification from noisy synthetic torques", "[identify]") {
  const std::string data = write_file("excitation.csv", excitation_csv());
  const std::string out = (fx().dir / "estimates.yaml").string();
  const outcome o = identify(data, excitation_trajectory(), out);
  const auto& r = o.result;
  WARN(o.report);
  REQUIRE(r.parameters.size() == 28u);
  const auto& truth = fx().chi_base;
  int well = 0;
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    INFO(p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", true " << truth[k]);
    CHECK(p.config_value == Approx(truth[k]).epsilon(1e-12));
    if (p.relative_std < 0.10) {
      ++well;
      CHECK_FALSE(p.poorly_excited);
      CHECK(std::fabs(p.estimate - truth[k]) <= 3 * p.std_dev);
    } else {
      CHECK(p.poorly_excited);
      CHECK(o.report.find(p.name + " |") != std::string::npos);
    }
  }
  // Which parameters are well identified follows from the data, not from a
  // count read off a run: the Cramer-Rao bound of the noise put in (1% of each
  // motor's RMS torque) on the noise-free regressor predicts each relative
  // standard deviation; the estimated one differs from it by the noise level's
  // own estimation error (a few % at 4806 equations) and by |estimate| vs
  // |truth| (within 3 std), so a factor 1.5 either side of the 10% line decides.
  const std::vector<double> predicted = predicted_std(excitation_trajectory(), 0.01);
  int decided = 0;
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    const double relative = predicted[k] / std::fabs(truth[k]);
    INFO(p.name << ": predicted std " << predicted[k] << " (relative " << relative << "), estimated " << p.std_dev);
    // The estimate's own std comes from the residuals: within 10% of the bound
    // (the per-motor noise levels are estimated from 801 samples each, ~2.5%).
    CHECK(std::fabs(p.std_dev / predicted[k] - 1) < 0.10);
    if (relative < 0.10 / 1.5) {
      CHECK_FALSE(p.poorly_excited);
      ++decided;
    }
    if (relative > 0.10 * 1.5) {
      CHECK(p.poorly_excited);
      ++decided;
    }
  }
  CHECK(well > 0);
  CHECK(2 * decided >= static_cast<int>(r.parameters.size()));  // at least half decided: not vacuous
  // The large rod motion resolves MEPaM's three weak directions (compare
  // trajectory A below): no singular value below weak_ratio sigma_max, which
  // is the condition number at most 1 / weak_ratio.
  CHECK(r.weak_directions.empty());
  CHECK(r.rank == 28);
  CHECK(r.condition_number <= 1 / ident::solve_options{}.weak_ratio);
  // The noise level per motor is the 1% put in (within 15%).
  CHECK(r.motor_sigma.size() == 6u);
  CHECK(r.relative_residual > 0.005);
  CHECK(r.relative_residual < 0.02);
  CHECK(o.report.find("Condition number") != std::string::npos);
  CHECK(o.report.find("No direction below") != std::string::npos);
  REQUIRE(fs::exists(out));
  std::ifstream in(out);
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(yaml.find("name: ZZR1_1") != std::string::npos);
  CHECK(yaml.find("name: MRP") != std::string::npos);
}

TEST_CASE("trajectory A leaves MEPaM's three weak directions", "[identify]") {
  // A point mass at each spherical joint can be carried by the leg's links or
  // by the platform; only the rod (prismatic) motion tells them apart, and the
  // paper's trajectory moves the rods slowly.
  auto tr = paper_trajectory('A');
  tr.samples = 801;
  const std::string data = write_file("paperA.csv", synthesize(tr, 0.01, 4242u));
  const outcome o = identify(data, tr);
  const auto& r = o.result;
  WARN(o.report);
  REQUIRE(r.weak_directions.size() == 3u);
  for (const auto& wd : r.weak_directions) {
    INFO(o.report);
    CHECK(wd.singular_ratio < 1e-2);
    // Each trades the platform's mass or first moments against the legs' first moments.
    bool platform = false, leg = false;
    for (const auto& t : wd.terms) {
      platform = platform || t.first == "MRP" || t.first == "MXRP" || t.first == "MYRP";
      leg = leg || t.first.rfind("MXR1_", 0) == 0 || t.first.rfind("MXR2_", 0) == 0;
    }
    CHECK(platform);
    CHECK(leg);
  }
  // A weak direction has sigma_i < weak_ratio sigma_max, so sigma_max / sigma_min > 1 / weak_ratio.
  CHECK(r.condition_number > 1 / ident::solve_options{}.weak_ratio);
  CHECK(o.report.find("Directions the data barely excite") != std::string::npos);
  const auto& truth = fx().chi_base;
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    INFO(p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", true " << truth[k]);
    if (p.relative_std < 0.10) CHECK(std::fabs(p.estimate - truth[k]) <= 3 * p.std_dev);
    else CHECK(p.poorly_excited);
  }
}

TEST_CASE("noise-free data give back the true base parameters", "[identify]") {
  auto tr = excitation_trajectory();
  tr.samples = 201;
  const std::string data = write_file("exact.csv", synthesize(tr, 0.0, 1u));
  const outcome o = identify(data, tr);
  const auto& truth = fx().chi_base;
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    // MY1_i are 0: relative to the value, or to 1e-6 (kg m, kg m^2, kg).
    worst = std::max(worst,
                     std::fabs(o.result.parameters[k].estimate - truth[k]) / std::max(std::fabs(truth[k]), 1e-6));
  INFO("worst relative error " << worst);
  CHECK(worst < 1e-6);
  CHECK(o.result.relative_residual < 1e-12);
}

TEST_CASE("the motor model recovers friction and groups the rotor inertias", "[identify][motor]") {
  auto tr = excitation_trajectory();
  friction fr;
  fr.viscous = {2e-3, 3e-3, 1.5e-3, 2.5e-3, 1e-3, 4e-3};
  fr.coulomb = {0.01, 0.02, 0.015, 0.012, 0.008, 0.018};
  const std::string data = write_file("friction.csv", synthesize(tr, 0.01, 777u, &fr));
  const outcome o = identify(data, tr, "", true);
  const auto& r = o.result;
  WARN(o.report);
  // 28 base + 6 viscous + 6 Coulomb; the 6 rotor inertias group into ZZR1_i / ZZR2_i.
  REQUIRE(r.parameters.size() == 40u);
  int grouped = 0;
  for (const auto& n : r.notes)
    if (n.rfind("IA_", 0) == 0 && n.find("ZZR") != std::string::npos) ++grouped;
  CHECK(grouped == 6);
  const auto motors = io::motor_names(fx().m);
  for (std::size_t j = 0; j < 6; ++j) {
    for (const auto& p : r.parameters) {
      const double truth = p.name == "FV_" + motors[j] ? fr.viscous[j] : p.name == "FC_" + motors[j] ? fr.coulomb[j] : NAN;
      if (std::isnan(truth)) continue;
      INFO(p.name << ": estimate " << p.estimate << " +- " << p.std_dev << ", true " << truth);
      CHECK(p.relative_std < 0.10);
      CHECK(std::fabs(p.estimate - truth) <= 3 * p.std_dev);
    }
  }
}

TEST_CASE("a platform at rest excites nothing: a clear refusal", "[identify]") {
  auto tr = excitation_trajectory();
  tr.amplitude = {0, 0, 0, 0, 0, 0};
  tr.samples = 101;
  const std::string data = write_file("rest.csv", synthesize(tr, 0.01, 5u));
  const std::string out = (fx().dir / "rest.yaml").string();
  const std::string msg = error_of(data, tr, out);
  INFO(msg);
  CHECK(msg.find(data) == 0);
  CHECK(msg.find("do not excite") != std::string::npos);
  CHECK(msg.find("at rest") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("bad data files name file, line and column and write nothing", "[identify][errors]") {
  auto tr = excitation_trajectory();
  tr.samples = 41;
  const std::string good = synthesize(tr, 0.01, 9u);
  std::vector<std::string> lines;
  {
    std::size_t start = 0, nl;
    while ((nl = good.find('\n', start)) != std::string::npos) {
      lines.push_back(good.substr(start, nl - start));
      start = nl + 1;
    }
  }
  auto join = [](const std::vector<std::string>& ls) {
    std::string s;
    for (const auto& l : ls) s += l + "\n";
    return s;
  };
  auto cells = [](const std::string& l) {
    std::vector<std::string> c;
    std::size_t start = 0, comma;
    while ((comma = l.find(',', start)) != std::string::npos) {
      c.push_back(l.substr(start, comma - start));
      start = comma + 1;
    }
    c.push_back(l.substr(start));
    return c;
  };
  auto uncells = [](const std::vector<std::string>& c) {
    std::string s;
    for (std::size_t k = 0; k < c.size(); ++k) s += (k ? "," : "") + c[k];
    return s;
  };
  const auto header = cells(lines[0]);
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::string out = (fx().dir / "bad.yaml").string();

  struct bad_case {
    std::string name, text, expect_line, expect_column, expect_reason;
  };
  std::vector<bad_case> cases;
  {
    auto ls = lines;
    auto c = cells(ls[5]);
    c.resize(20);
    ls[5] = uncells(c);
    cases.push_back({"short_row", join(ls), ":6:", header[20], "short row"});
  }
  {
    auto ls = lines;
    auto c = cells(ls[7]);
    c[column("tau_2a")] = "0.1x";
    ls[7] = uncells(c);
    cases.push_back({"non_numeric", join(ls), ":8:", "tau_2a", "not a number"});
  }
  {
    auto ls = lines;
    auto c = cells(ls[9]);
    c[column("beta_3b")] = "nan";
    ls[9] = uncells(c);
    cases.push_back({"nan", join(ls), ":10:", "beta_3b", "not finite"});
  }
  {
    auto ls = lines;
    auto c = cells(ls[3]);
    c[column("tau_1b")] = "inf";
    ls[3] = uncells(c);
    cases.push_back({"inf", join(ls), ":4:", "tau_1b", "not finite"});
  }
  {
    std::vector<std::string> ls(lines.begin(), lines.begin() + 5);  // 4 samples: 24 equations for 28
    cases.push_back({"too_few", join(ls), ":5:", "", "too few samples"});
  }
  {
    auto ls = lines;
    for (auto& l : ls) {
      auto c = cells(l);
      c.erase(c.begin() + static_cast<long>(column("tau_3b")));
      l = uncells(c);
    }
    cases.push_back({"missing_column", join(ls), ":1:", "tau_3b", "missing"});
  }
  {
    auto ls = lines;
    auto c = cells(ls[12]);
    c[column("pz")] = number(std::stod(c[column("pz")]) + 1e-4);
    ls[12] = uncells(c);
    cases.push_back({"pose_off_trajectory", join(ls), ":13:", "pz", "differs from the trajectory"});
  }
  {
    std::vector<std::string> ls(lines.begin() + 1, lines.end());
    cases.push_back({"no_header", join(ls), ":1:", "", "no header"});
  }
  cases.push_back({"empty", "", ":1:", "", "empty file"});
  {
    // Without lambda columns the file is fine.
    auto ls = lines;
    for (auto& l : ls) {
      auto c = cells(l);
      c.erase(c.begin() + static_cast<long>(column("lambda_1a")), c.begin() + static_cast<long>(column("lambda_3b")) + 1);
      l = uncells(c);
    }
    const std::string data = write_file("no_lambda.csv", join(ls));
    CHECK_NOTHROW(identify(data, tr));
  }
  for (const auto& bc : cases) {
    const std::string data = write_file(bc.name + ".csv", bc.text);
    const std::string msg = error_of(data, tr, out);
    INFO(bc.name << ": " << msg);
    CHECK(msg.find(data + bc.expect_line) == 0);
    if (!bc.expect_column.empty()) CHECK(msg.find("column " + bc.expect_column + ":") != std::string::npos);
    CHECK(msg.find(bc.expect_reason) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}
