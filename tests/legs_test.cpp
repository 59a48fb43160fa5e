// Leg types (legs/): recognition and refusal at load time, the closed forms
// (written once, instantiated on double here and on the generator's program)
// against the forward kinematics, the generated igm against the runtime, and a
// Gough–Stewart platform of U-P legs against independent actuator forces.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/generator/regressor.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/legs/leg_type.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/mechanical_energy.hpp"
#include "support/reference_csv.hpp"

using namespace pkmdyn;
using Catch::Contains;

namespace {

const std::string gough_stewart = "tests/data/legs/gough_stewart.yaml";
// One config or more of each leg type.
const std::vector<std::string> all_types = {"configs/mepam.yaml",
                                            gough_stewart,
                                            "tests/data/legs/gough_stewart_irregular.yaml",
                                            "configs/hexa.yaml",
                                            "tests/data/legs/hexa_irregular.yaml",
                                            "tests/data/legs/hexaglide.yaml",
                                            "tests/data/legs/hexaglide_irregular.yaml"};
const std::string reference_dir = "/work/shared/data/reference/";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with the first `from` replaced by `to`.
std::string mutate(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

std::string refusal(const std::string& text) {
  try {
    gen::parse_mechanism(text, "bad.yaml");
  } catch (const input_error& e) {
    return e.what();
  }
  return "";
}

int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  REQUIRE(pos != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n';
  return line;
}

platform_state pose(const std::array<double, 6>& x) {
  pose_coordinates c;
  c.x = x;
  return platform_state_from_coordinates(c);
}

}  // namespace

TEST_CASE("legs are recognised from the KK table", "[legs]") {
  for (const auto& leg : gen::load_mechanism("configs/mepam.yaml").legs)
    CHECK(legs::type_of(leg) == legs::leg_type::planar_2rp);
  for (const auto& leg : gen::load_mechanism(gough_stewart).legs) CHECK(legs::type_of(leg) == legs::leg_type::u_p);
  for (const auto& leg : gen::load_mechanism("configs/hexa.yaml").legs) CHECK(legs::type_of(leg) == legs::leg_type::r_u);
  for (const auto& leg : gen::load_mechanism("tests/data/legs/hexaglide.yaml").legs)
    CHECK(legs::type_of(leg) == legs::leg_type::p_u);
}

TEST_CASE("legs of no known type, an elbow on a one-root leg, a tip a leg cannot carry: refused", "[legs]") {
  const std::string mepam = slurp("configs/mepam.yaml");
  const std::string gs = slurp(gough_stewart);
  SECTION("a fifth type: R, R, R without a U") {
    const std::string text = mutate(mepam, "type: P, active: false", "type: R, active: false");
    const std::string msg = refusal(text);
    INFO(msg);
    CHECK_THAT(msg, Contains("bad.yaml:" + std::to_string(line_of(text, "  - name: \"1\"")) + ": legs[0]: leg 1 is of "
                             "no known leg type: not 2R-P (its joints are not R, R, P), not U-P (its joints are not R, "
                             "R, P), not R-U (joints 2 and 3 do not form an orthogonal U at frame 2's origin (joint 3: "
                             "b = d = r = 0, alpha = +-pi/2)), not P-U (its joints are not P, R, R); the leg types are "
                             "2R-P, U-P, R-U, P-U"));
  }
  SECTION("a U-P leg whose prismatic axis misses the U") {
    const std::string text = mutate(gs, "{type: P, active: true, gamma: pi/2", "{type: P, active: true, d: 0.01, gamma: pi/2");
    CHECK_THAT(refusal(text), Contains("legs[0]: leg 1 is of no known leg type") &&
                                  Contains("not U-P (the prismatic axis does not pass through the U"));
  }
  SECTION("elbow on a U-P leg") {
    const std::string text = mutate(gs, "  - name: \"2\"\n", "  - name: \"2\"\n    elbow: -1\n");
    CHECK_THAT(refusal(text), Contains("bad.yaml:" + std::to_string(line_of(text, "elbow: -1")) +
                                       ": legs[1].elbow: leg 2 is a U-P leg, whose inverse geometry has one root: it "
                                       "takes no elbow"));
  }
  SECTION("a tip off a U-P leg's prismatic axis") {
    const std::string text = mutate(gs, "  - name: \"3\"\n", "  - name: \"3\"\n    tip: [0.01, 0, 0.01]\n");
    CHECK_THAT(refusal(text), Contains("bad.yaml:" + std::to_string(line_of(text, "  - name: \"3\"")) +
                                       ": legs[2]: leg 3 is of no known leg type") &&
                                  Contains("not U-P (its vertex is not on the prismatic axis (tip must be [0, 0, t]))"));
  }
  SECTION("an R-U leg whose tip is off frame 3's x axis") {
    const std::string hexa = slurp("tests/data/legs/hexa_irregular.yaml");
    const std::string text = mutate(hexa, ", 0, 0]\n    bodies:", ", 0.01, 0]\n    bodies:");
    CHECK_THAT(refusal(text), Contains("legs[0]: leg 1 is of no known leg type") &&
                                  Contains("not R-U (the vertex is not on frame 3's x axis away from the U (tip must be "
                                           "[L, 0, 0], L non-zero)"));
  }
  SECTION("an R-U leg whose U sits on the crank's axis") {
    const std::string hexa = slurp("configs/hexa.yaml");
    const std::string text = mutate(hexa, "{type: R, active: false, d: lc}", "{type: R, active: false}");
    CHECK_THAT(refusal(text), Contains("legs[0]: leg 1 is of no known leg type") &&
                                  Contains("not R-U (the U lies on the crank's axis (joint 2: d and r sin alpha both 0))"));
  }
  SECTION("elbow 2 on an R-U leg") {
    const std::string hexa = slurp("configs/hexa.yaml");
    const std::string text = mutate(hexa, "elbow: 1", "elbow: 2");
    CHECK_THAT(refusal(text), Contains("bad.yaml:" + std::to_string(line_of(text, "elbow: 2")) + ": legs[0].elbow"));
  }
}

TEST_CASE("closed forms put the vertex where it was asked (DGM of the leg after its IGM)", "[legs]") {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string& path : all_types) {
    const auto m = gen::load_mechanism(path);
    double worst = 0;
    int solved = 0;
    for (int k = 0; k < 200; ++k) {
      const std::array<double, 6> x = {(*m.home)[0] + 0.015 * u(rng), (*m.home)[1] + 0.015 * u(rng),
                                       (*m.home)[2] + 0.015 * u(rng), 0.08 * u(rng), 0.08 * u(rng), 0.08 * u(rng)};
      const platform_state s = pose(x);
      const Eigen::Matrix3d R = runtime::rotation_matrix(s.R);
      for (int i = 0; i < static_cast<int>(m.legs.size()); ++i) {
        const Eigen::Vector3d v =
            runtime::to_vector(s.p) + R * runtime::to_vector(m.vertices[static_cast<std::size_t>(i)]);
        const Eigen::Vector3d q = runtime::leg_inverse_geometry(m, i, v);
        worst = std::max(worst, (runtime::leg_vertex(m, i, q) - v).norm());
        ++solved;
      }
    }
    INFO(path << ": " << solved << " legs solved, worst vertex error " << worst << " m");
    CHECK(worst < 1e-14);
  }
}

TEST_CASE("U-P branch rule: both U angles 0 at the Gough–Stewart home, l > 0, cos q2 > 0", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  const auto q = runtime::inverse_geometry(m, pose(*m.home));
  for (const auto& qi : q) {
    CHECK(std::abs(qi[0]) < 1e-12);
    CHECK(std::abs(qi[1]) < 1e-12);
    CHECK(qi[2] > 0.3);
  }
}

TEST_CASE("R-U and P-U branch rules: the knee's sign, the rod's direction and cos q3 > 0 along the trajectories",
          "[legs]") {
  // The signs from the runtime's KK frames (not from the leg types' branch_of).
  for (const std::string stem : {"configs/hexa", "tests/data/legs/hexaglide"}) {
    const auto m = gen::load_mechanism(stem + ".yaml");
    const bool rotary = stem == "configs/hexa";
    const auto tr = gen::load_trajectory(rotary ? "configs/trajectories/hexa.yaml" : stem + "-traj.yaml");
    int checked = 0;
    for (int k = 0; k < tr.samples; k += 5) {
      const auto q = runtime::inverse_geometry(m, evaluate(tr, tr.time(k)));
      for (int i = 0; i < 6; ++i) {
        const auto T = runtime::leg_frames(m, i, q[static_cast<std::size_t>(i)]);
        const Eigen::Vector3d z1 = T[0].linear().col(2), o1 = T[0].translation(), c = T[1].translation();
        const Eigen::Vector3d v = runtime::leg_vertex(m, i, q[static_cast<std::size_t>(i)]);
        const double sign = rotary ? z1.dot((c - o1).cross(v - c)) : z1.dot(v - c);
        CHECK(sign * m.legs[static_cast<std::size_t>(i)].elbow > 0);
        CHECK(std::cos(q[static_cast<std::size_t>(i)][2]) > 0);
        ++checked;
      }
    }
    INFO(stem << ": " << checked << " legs checked");
    CHECK(checked > 100);
  }
}

TEST_CASE("the generated igm (interpreted) equals the runtime's", "[legs]") {
  for (const std::string& path : all_types) {
    const auto m = gen::load_mechanism(path);
    const auto ref = gen::compute_reference_values(m);
    const auto f = gen::build_function(m, "igm", gen::emission_mode::fixed, ref);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int k = 0; k < 50; ++k) {
      const std::array<double, 6> x = {(*m.home)[0] + 0.02 * u(rng), (*m.home)[1] + 0.02 * u(rng),
                                       (*m.home)[2] + 0.02 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
      const platform_state s = pose(x);
      const auto q = runtime::inverse_geometry(m, s);
      std::vector<std::vector<double>> out;
      REQUIRE(f.ir.evaluate({std::vector<double>(s.R.begin(), s.R.end()), std::vector<double>(s.p.begin(), s.p.end())},
                            out) == 0);
      for (std::size_t i = 0; i < q.size(); ++i)
        for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(std::remainder(out[0][3 * i + j] - q[i][j], 2 * 3.14159265358979323846)));
    }
    INFO(path << ": worst |q_generated - q_runtime| " << worst);
    CHECK(worst < 1e-13);
  }
}

TEST_CASE("Gough–Stewart: pipelines reproduce independent actuator forces", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  const auto ref = gen::compute_reference_values(m);
  const auto table = test::read_csv(reference_dir + "gough-stewart.csv");
  const auto traj = gen::load_trajectory(reference_dir + "gough-stewart-traj.yaml");
  const int lam0 = table.column("lambda1_3"), q0 = table.column("q1_1");
  for (const char* name : {"pipeline_ki_full", "pipeline_noc_full"}) {
    const auto f = gen::build_function(m, name, gen::emission_mode::fixed, ref);
    std::vector<std::vector<double>> got(6), want(6), gotq(18), wantq(18);
    for (const auto& row : table.rows) {
      const platform_state s = evaluate(traj, row[0]);
      std::vector<std::vector<double>> in = {std::vector<double>(s.R.begin(), s.R.end()),
                                             std::vector<double>(s.p.begin(), s.p.end()),
                                             std::vector<double>(s.v.begin(), s.v.end()),
                                             std::vector<double>(s.omega.begin(), s.omega.end()),
                                             std::vector<double>(s.vdot.begin(), s.vdot.end()),
                                             std::vector<double>(s.omegadot.begin(), s.omegadot.end()),
                                             std::vector<double>(6, 0.0)};
      std::vector<std::vector<double>> out;
      REQUIRE(f.ir.evaluate(in, out) == 0);
      for (int k = 0; k < 6; ++k) {
        got[k].push_back(out[1][k]);
        want[k].push_back(row[lam0 + k]);
      }
      for (int k = 0; k < 18; ++k) {
        gotq[k].push_back(out[0][k]);
        wantq[k].push_back(row[q0 + k]);
      }
    }
    double worst_q = 0, worst_lambda = 0;
    for (int k = 0; k < 18; ++k) worst_q = std::max(worst_q, test::relative_column_error(gotq[k], wantq[k]));
    for (int k = 0; k < 6; ++k) worst_lambda = std::max(worst_lambda, test::relative_column_error(got[k], want[k]));
    std::printf("[legs] Gough-Stewart %s vs the reference: joint values %.2g, lambda %.2g (relative)\n", name, worst_q,
                worst_lambda);
    CHECK(worst_q < 1e-10);
    CHECK(worst_lambda < 1e-10);
  }
}

TEST_CASE("Gough–Stewart: base parameters, rules against the numeric rank", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  gen::grouping_options rules_only;
  rules_only.numeric_completion = false;
  const auto by_rules = gen::base_parameters_by_rules(m, rules_only);
  const auto set = gen::base_parameters_by_rules(m);
  const auto rank = gen::check_minimality(m, set);
  std::printf("[legs] Gough-Stewart base parameters: %zu from the rules alone, %zu with numeric completion, numeric "
              "rank %d, base regressor reproduces the full one to %.2g\n",
              by_rules.parameters.size(), set.parameters.size(), rank.numeric_rank, rank.reconstruction_error);
  CHECK(static_cast<int>(set.parameters.size()) == rank.numeric_rank);
  CHECK(rank.reconstruction_error < 1e-10);
}

TEST_CASE("Gough–Stewart: KI = NOC (projection and dense), base = full, along the reference trajectory", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  const auto ref = gen::compute_reference_values(m);
  const auto set = gen::base_parameters_by_rules(m);
  const auto placement = gen::placement_of(set);
  const std::vector<double> chi = m.standard_parameters(), chi_base = set.base_values(chi);
  const auto traj = gen::load_trajectory(reference_dir + "gough-stewart-traj.yaml");
  const std::vector<std::string> names = {"idm_ki_full", "idm_noc_full", "idm_noc_full_dense", "idm_ki_base",
                                          "idm_noc_base"};
  std::vector<gen::model_function> f;
  for (const auto& n : names) f.push_back(gen::build_function(m, n, gen::emission_mode::inertia, ref, &placement));
  std::vector<std::vector<std::vector<double>>> lambda(names.size(), std::vector<std::vector<double>>(6));
  for (int s = 0; s < traj.samples; s += 4) {
    const platform_state ps = evaluate(traj, traj.time(s));
    const mechanism_state st = runtime::solve_kinematics(m, ps);
    std::vector<double> q, qd, qdd;
    for (const auto& leg : st.legs) {
      q.insert(q.end(), leg.q.begin(), leg.q.end());
      qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
      qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
    }
    auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
    for (std::size_t k = 0; k < names.size(); ++k) {
      const bool base = names[k].find("_base") != std::string::npos;
      std::vector<std::vector<double>> in = {q, qd, qdd, std::vector<double>(ps.R.begin(), ps.R.end()),
                                             v(ps.p), v(ps.v), v(ps.omega), v(ps.vdot), v(ps.omegadot),
                                             std::vector<double>(6, 0.0), base ? chi_base : chi};
      std::vector<std::vector<double>> out;
      REQUIRE(f[k].ir.evaluate(in, out) == 0);
      for (int j = 0; j < 6; ++j) lambda[k][static_cast<std::size_t>(j)].push_back(out[0][static_cast<std::size_t>(j)]);
    }
  }
  for (std::size_t k = 1; k < names.size(); ++k) {
    double worst = 0;
    for (std::size_t j = 0; j < 6; ++j) worst = std::max(worst, test::relative_column_error(lambda[k][j], lambda[0][j]));
    INFO(names[k] << " against idm_ki_full: " << worst);
    CHECK(worst < 1e-10);
  }
}

TEST_CASE("Gough–Stewart: power balance lambda . ldot = dE/dt along the reference trajectory", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  const auto ref = gen::compute_reference_values(m);
  const auto f = gen::build_function(m, "idm_ki_full", gen::emission_mode::fixed, ref);
  const auto traj = gen::load_trajectory(reference_dir + "gough-stewart-traj.yaml");
  auto state = [&](double t) { return runtime::solve_kinematics(m, evaluate(traj, t)); };
  const double h = 2e-3;
  double num = 0, den = 0;
  for (int k = 4; k < traj.samples - 4; k += 4) {
    const double t = traj.time(k);
    const mechanism_state st = state(t);
    std::vector<double> q, qd, qdd;
    for (const auto& leg : st.legs) {
      q.insert(q.end(), leg.q.begin(), leg.q.end());
      qd.insert(qd.end(), leg.qd.begin(), leg.qd.end());
      qdd.insert(qdd.end(), leg.qdd.begin(), leg.qdd.end());
    }
    const platform_state& ps = st.platform;
    auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
    std::vector<std::vector<double>> out;
    REQUIRE(f.ir.evaluate({q, qd, qdd, std::vector<double>(ps.R.begin(), ps.R.end()), v(ps.p), v(ps.v), v(ps.omega),
                           v(ps.vdot), v(ps.omegadot), std::vector<double>(6, 0.0)},
                          out) == 0);
    double power = 0;
    for (std::size_t i = 0; i < 6; ++i) power += out[0][i] * st.legs[i].qd[2];  // the slider is each leg's active joint
    const double de = test::derivative([&](double x) { return test::own_energy(m, state(x)); }, t, h);
    num = std::max(num, std::abs(power - de));
    den = std::max(den, std::abs(power));
  }
  std::printf("[legs] Gough-Stewart power balance: max |lambda . ldot - dE/dt| / max |lambda . ldot| = %.2g\n",
              num / den);
  CHECK(num / den < 1e-10);
}

TEST_CASE("Gough–Stewart: the direct models invert the inverse one", "[legs]") {
  const auto m = gen::load_mechanism(gough_stewart);
  const auto ref = gen::compute_reference_values(m);
  const auto idm = gen::build_function(m, "pipeline_ki_full", gen::emission_mode::fixed, ref);
  const auto traj = gen::load_trajectory(reference_dir + "gough-stewart-traj.yaml");
  auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
  for (const char* name : {"ddm_ki_full", "ddm_noc_full"}) {
    const auto ddm = gen::build_function(m, name, gen::emission_mode::fixed, ref);
    double worst = 0, scale = 0;
    for (int k = 0; k < traj.samples; k += 8) {
      const platform_state ps = evaluate(traj, traj.time(k));
      const mechanism_state st = runtime::solve_kinematics(m, ps);
      const std::vector<double> R(ps.R.begin(), ps.R.end()), w(6, 0.0);
      std::vector<std::vector<double>> out, back;
      REQUIRE(idm.ir.evaluate({R, v(ps.p), v(ps.v), v(ps.omega), v(ps.vdot), v(ps.omegadot), w}, out) == 0);
      REQUIRE(ddm.ir.evaluate({R, v(ps.p), v(ps.v), v(ps.omega), out[1], w}, back) == 0);
      for (std::size_t i = 0; i < 6; ++i) {
        worst = std::max(worst, std::abs(back[0][i] - st.legs[i].qdd[2]));
        scale = std::max(scale, std::abs(st.legs[i].qdd[2]));
      }
      for (int j = 0; j < 3; ++j) {
        worst = std::max({worst, std::abs(back[1][j] - ps.vdot[j]), std::abs(back[1][j + 3] - ps.omegadot[j])});
        scale = std::max({scale, std::abs(ps.vdot[j]), std::abs(ps.omegadot[j])});
      }
    }
    std::printf("[legs] Gough-Stewart %s(pipeline_ki_full): max error %.2g of accelerations up to %.3g\n", name, worst,
                scale);
    CHECK(worst < 1e-10 * scale);
  }
}
