// The mechanism loader: MEPaM's config loads with the values of mepam-model.md,
// angles keep their exact multiple of pi, and every kind of bad config is
// refused with "file:line: key: reason".
#include "pkmdyn/generator/mechanism.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pkmdyn/errors.hpp"

using Catch::Contains;
using pkmdyn::gen::load_mechanism;
using pkmdyn::gen::parse_mechanism;

namespace {

const double pi = 3.14159265358979323846;

std::string mepam_path() { return std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml"; }

std::string mepam_text() {
  std::ifstream in(mepam_path());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  REQUIRE(pos != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

// MEPaM's text with the first occurrence of `from` replaced by `to`.
std::string mutate(const std::string& from, const std::string& to) {
  std::string text = mepam_text();
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

// The message with which the text is refused ("" when it loads).
std::string refusal(const std::string& text, const std::string& source = "bad.yaml") {
  try {
    parse_mechanism(text, source);
  } catch (const pkmdyn::input_error& e) {
    return e.what();
  }
  return "";
}

// "bad.yaml:<line>: <key>: " — the message prefix every refusal must carry.
std::string where(int line, const std::string& key) { return "bad.yaml:" + std::to_string(line) + ": " + key + ": "; }

// Refusal of MEPaM with `from` replaced by `to`, the error expected at the line
// of `at` (in the mutated text) and key `key`.
void check_refused(const std::string& from, const std::string& to, const std::string& at, const std::string& key,
                   const std::string& reason) {
  const std::string text = mutate(from, to);
  const std::string msg = refusal(text);
  INFO("message: " << msg);
  CHECK_THAT(msg, Contains(where(line_of(text, at), key)));
  CHECK_THAT(msg, Contains(reason));
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("pkmdyn-" + name)).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("MEPaM loads with the values of mepam-model.md", "[mechanism]") {
  const auto m = load_mechanism(mepam_path());
  CHECK(m.name == "mepam");
  CHECK(m.source == mepam_path());
  CHECK(m.gravity == std::array<double, 3>{0, 0, -9.81});
  CHECK(m.limits.leg_condition == 1e-6);
  CHECK(m.limits.parallel_condition == 1e6);
  CHECK_FALSE(m.limits.length_scale.has_value());
  REQUIRE(m.legs.size() == 3);
  REQUIRE(m.home.has_value());
  CHECK(*m.home == std::array<double, 6>{0, 0, 0.26, 0, 0, 0});

  // Table 1.
  const long gamma_num[3] = {1, 7, 11}, gamma_den[3] = {2, 6, 6};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& leg = m.legs[i];
    INFO("leg " << i);
    CHECK(leg.name == std::to_string(i + 1));
    CHECK(leg.elbow == 1);
    CHECK(leg.motors == std::vector<double>{1, 0, 1, 1});
    CHECK(leg.active_count() == 2);
    REQUIRE(leg.joints.size() == 3);
    const auto& j1 = leg.joints[0];
    CHECK(j1.type == pkmdyn::joint_type::revolute);
    CHECK(j1.active);
    CHECK(j1.gamma.exact);
    CHECK(j1.gamma.pi_num == gamma_num[i]);
    CHECK(j1.gamma.pi_den == gamma_den[i]);
    CHECK(j1.gamma.value == Approx(gamma_num[i] * pi / gamma_den[i]).epsilon(1e-15));
    CHECK(j1.b == 0.11);
    CHECK(j1.alpha.exact);
    CHECK(j1.alpha.pi_num == 1);
    CHECK(j1.alpha.pi_den == 2);
    CHECK(j1.d == 0.0);
    CHECK(j1.r == 0.167);
    CHECK(j1.theta.exact);
    CHECK(j1.theta.pi_num == 0);
    CHECK_FALSE(j1.range.has_value());
    const auto& j2 = leg.joints[1];
    CHECK(j2.type == pkmdyn::joint_type::revolute);
    CHECK(j2.active);
    CHECK(j2.gamma.pi_num == 0);
    CHECK(j2.alpha.pi_num == 0);
    CHECK(j2.b == 0.0);
    CHECK(j2.d == 0.137);
    CHECK(j2.r == 0.0);
    const auto& j3 = leg.joints[2];
    CHECK(j3.type == pkmdyn::joint_type::prismatic);
    CHECK_FALSE(j3.active);
    CHECK(j3.alpha.exact);
    CHECK(j3.alpha.pi_num == 1);
    CHECK(j3.alpha.pi_den == 1);
    CHECK(j3.alpha.value == pi);
    CHECK(j3.d == 0.1375);
    CHECK(j3.theta.pi_num == 0);
    REQUIRE(j3.range.has_value());
    CHECK((*j3.range)[0] < 0.115);  // l at home
    CHECK((*j3.range)[1] > 0.2);

    // Table 2.
    REQUIRE(leg.bodies.size() == 3);
    const auto& b1 = leg.bodies[0];
    CHECK(b1.J == std::array<double, 9>{2.851e-6, 0, -0.7160e-6, 0, 196.5e-6, 0, -0.7160e-6, 0, 199.0e-6});
    CHECK(b1.ms == std::array<double, 3>{0.0021, 0, -5.913e-6});
    CHECK(b1.m == 0.0415);
    const auto& b2 = leg.bodies[1];
    CHECK(b2.J == std::array<double, 9>{25.28e-6, 2.961e-6, 15.32e-6, 2.961e-6, 266.6e-6, -0.0150e-6, 15.32e-6,
                                        -0.0150e-6, 243.6e-6});
    CHECK(b2.ms == std::array<double, 3>{0.0023, 3.906e-5, -4.576e-4});
    CHECK(b2.m == 0.0544);
    const auto& b3 = leg.bodies[2];
    CHECK(b3.J == std::array<double, 9>{524.9e-6, 0, 0, 0, 524.9e-6, 0, 0, 0, 0.1970e-6});
    CHECK(b3.ms == std::array<double, 3>{0, 0, -3.94e-3});
    CHECK(b3.m == 0.0394);
    CHECK(b3.chi() == std::array<double, 10>{524.9e-6, 0, 0, 524.9e-6, 0, 0.1970e-6, 0, 0, -3.94e-3, 0.0394});
    for (const auto& b : leg.bodies) CHECK(pkmdyn::gen::check_body(b).empty());
  }
  CHECK(m.legs[1].joints[0].gamma.value == Approx(7 * pi / 6).epsilon(1e-15));

  // Eq. 5 and Table 2 for the platform.
  REQUIRE(m.vertices.size() == 3);
  CHECK(m.vertices[0] == std::array<double, 3>{0.052, 0, 0});
  CHECK(m.vertices[1][0] == -0.026);
  CHECK(m.vertices[1][1] == Approx(0.052 * std::cos(pi / 6)).epsilon(1e-15));
  CHECK(m.vertices[2][1] == Approx(-0.052 * std::cos(pi / 6)).epsilon(1e-15));
  CHECK(m.vertices[2][2] == 0.0);
  CHECK(m.length_scale() == Approx(0.052).epsilon(1e-14));
  CHECK(m.platform.J == std::array<double, 9>{34.16e-6, -0.0500e-6, -0.0070e-6, -0.0500e-6, 34.10e-6, 0.0160e-6,
                                              -0.0070e-6, 0.0160e-6, 63.13e-6});
  CHECK(m.platform.ms == std::array<double, 3>{3.723e-6, -6.101e-6, 33.97e-6});
  CHECK(m.platform.m == 0.0809);
  CHECK(pkmdyn::gen::check_body(m.platform).empty());
}

TEST_CASE("angles snap to exact multiples of pi", "[mechanism]") {
  SECTION("a numeric pi/2 is exact pi/2") {
    const auto m = parse_mechanism(mutate("gamma: pi/2,", "gamma: 1.5707963267948966,"), "x.yaml");
    const auto& g = m.legs[0].joints[0].gamma;
    CHECK(g.exact);
    CHECK(g.pi_num == 1);
    CHECK(g.pi_den == 2);
    CHECK(g.value == Approx(pi / 2).epsilon(1e-16));
  }
  SECTION("a numeric pi a few ulps off is exact pi") {
    const auto m = parse_mechanism(mutate("alpha: pi, d: d2", "alpha: 3.1415926535897, d: d2"), "x.yaml");
    // 3.1415926535897 is 9e-14 from pi: within 1e-12, so snapped.
    const auto& a = m.legs[0].joints[2].alpha;
    CHECK(a.exact);
    CHECK(a.pi_num == 1);
    CHECK(a.pi_den == 1);
  }
  SECTION("a numeric angle far from pi/2 multiples stays inexact") {
    // Joint 1's alpha: the leg stays 2R-P whatever it is.
    const auto m = parse_mechanism(mutate("alpha: pi/2, d: wx", "alpha: 3.14159, d: wx"), "x.yaml");
    const auto& a = m.legs[0].joints[0].alpha;
    CHECK_FALSE(a.exact);
    CHECK(a.value == 3.14159);
  }
  SECTION("a numeric 7*pi/6 is not snapped (only multiples of pi/2 are)") {
    const auto m = parse_mechanism(mutate("gamma: 7*pi/6,", "gamma: 3.6651914291880923,"), "x.yaml");
    CHECK_FALSE(m.legs[1].joints[0].gamma.exact);
  }
  SECTION("symbolic multiples of pi, through constants and sums") {
    std::string text = mutate("  psi: pi/6\n", "  psi: pi/6\n  g3: 3*psi + 4*pi/3\n");
    text.replace(text.find("gamma: 11*pi/6,"), 15, "gamma: g3,");
    const auto m = parse_mechanism(text, "x.yaml");
    const auto& g = m.legs[2].joints[0].gamma;
    CHECK(g.exact);
    CHECK(g.pi_num == 11);
    CHECK(g.pi_den == 6);
  }
  SECTION("a symbolic rational multiple with a large denominator stays inexact") {
    const auto m = parse_mechanism(mutate("gamma: pi/2,", "gamma: pi/1001,"), "x.yaml");
    CHECK_FALSE(m.legs[0].joints[0].gamma.exact);
    CHECK(m.legs[0].joints[0].gamma.value == Approx(pi / 1001).epsilon(1e-15));
  }
  SECTION("theta of a prismatic joint is an angle too") {
    const auto m = parse_mechanism(mutate("alpha: pi, d: d2", "alpha: pi, theta: -pi/2, d: d2"), "x.yaml");
    const auto& t = m.legs[0].joints[2].theta;
    CHECK(t.exact);
    CHECK(t.pi_num == -1);
    CHECK(t.pi_den == 2);
  }
}

TEST_CASE("lengths within 1e-15 of zero are zero", "[mechanism]") {
  const auto m = parse_mechanism(mutate("  wx: 0 ", "  wx: 1e-16 "), "x.yaml");
  CHECK(m.legs[0].joints[0].d == 0.0);
  CHECK_FALSE(std::signbit(parse_mechanism(mutate("  wx: 0 ", "  wx: -1e-16 "), "x.yaml").legs[0].joints[0].d));
  CHECK(parse_mechanism(mutate("  wx: 0 ", "  wx: 1e-14 "), "x.yaml").legs[0].joints[0].d == 1e-14);
}

TEST_CASE("optional fields take their defaults", "[mechanism]") {
  std::string text = mepam_text();
  for (const char* s : {"    elbow: 1\n", "    motors: [[1, 0], [1, 1]]\n"}) {
    for (auto pos = text.find(s); pos != std::string::npos; pos = text.find(s)) text.erase(pos, std::strlen(s));
  }
  for (const char* s : {"gravity: [0, 0, -9.81]\n", "home: [0, 0, 0.26, 0, 0, 0]\n"})
    text.erase(text.find(s), std::strlen(s));
  const char* limits = "limits:\n  leg_condition: 1e-6\n  parallel_condition: 1e6\n";
  text.erase(text.find(limits), std::strlen(limits));
  const auto m = parse_mechanism(text, "x.yaml");
  CHECK(m.legs[0].elbow == 1);
  CHECK(m.legs[2].motors == std::vector<double>{1, 0, 0, 1});
  CHECK(m.gravity == std::array<double, 3>{0, 0, -9.81});
  CHECK_FALSE(m.home.has_value());
  CHECK(m.limits.leg_condition == 1e-6);
  CHECK(m.limits.parallel_condition == 1e6);

  const auto m2 = parse_mechanism(mutate("    elbow: 1\n", "    elbow: -1\n"), "x.yaml");
  CHECK(m2.legs[0].elbow == -1);
  const auto m3 = parse_mechanism(
      mutate("  parallel_condition: 1e6\n", "  parallel_condition: 1e6\n  length_scale: 0.05\n"), "x.yaml");
  REQUIRE(m3.limits.length_scale.has_value());
  CHECK(m3.length_scale() == 0.05);
}

TEST_CASE("refused: YAML syntax error", "[mechanism][errors]") {
  SECTION("an unclosed flow sequence") {
    const std::string msg = refusal("name: mepam\ngravity: [0, 0, -9.81\nlegs: []\n");
    CHECK_THAT(msg, Contains("bad.yaml:3: YAML syntax error"));  // where yaml-cpp notices it
  }
  SECTION("a bad indentation inside MEPaM") {
    const std::string text = mutate("    elbow: 1\n", "    elbow: 1\n   motors_bad: [\n");
    const std::string msg = refusal(text);
    CHECK_THAT(msg, Contains("bad.yaml:" + std::to_string(line_of(text, "   motors_bad")) + ": YAML syntax error"));
  }
  SECTION("a tab in the indentation") {
    CHECK_THAT(refusal("name: x\n\tlegs: 1\n"), Contains("bad.yaml:2: YAML syntax error") && Contains("tab"));
  }
  SECTION("an unterminated quote") {
    CHECK_THAT(refusal(mutate("  - name: \"2\"\n", "  - name: \"2\n")),
               Contains("bad.yaml:") && Contains("YAML syntax error"));
  }
}

TEST_CASE("refused: unknown keys, at every level", "[mechanism][errors]") {
  SECTION("top level") { check_refused("home: [", "colour: red\nhome: [", "colour:", "colour", "unknown key"); }
  SECTION("in a joint") {
    check_refused("{type: R, active: true, d: d1}", "{type: R, active: true, d: d1, offset: 0}", "offset: 0",
                  "legs[0].joints[1].offset", "unknown key");
  }
  SECTION("in a leg") {
    check_refused("    elbow: 1\n", "    elbow: 1\n    color: 2\n", "color:", "legs[0].color", "unknown key");
  }
  SECTION("in a body") {
    check_refused("ms: [0, 0, -3.94e-3], m: 0.0394}", "ms: [0, 0, -3.94e-3], m: 0.0394, com: 1}", "com: 1}",
                  "legs[0].bodies[2].com", "unknown key");
  }
  SECTION("in limits") {
    check_refused("  leg_condition: 1e-6\n", "  leg_condition: 1e-6\n  leg_cond: 3\n", "leg_cond:", "limits.leg_cond",
                  "unknown key");
  }
  SECTION("in the platform") {
    check_refused("  vertices:", "  mass: 1\n  vertices:", "mass: 1", "platform.mass", "unknown key");
  }
  SECTION("duplicate key") {
    check_refused("  d3: 0.052\n", "  d3: 0.052\n  d3: 0.053\n", "d3: 0.053", "constants.d3", "duplicate key");
  }
}

TEST_CASE("refused: missing fields", "[mechanism][errors]") {
  SECTION("mass of the platform") {
    check_refused("    m: 0.0809\n", "", "    J: [[34.16e-6", "platform.body.m", "missing field");
  }
  SECTION("joint type") {
    check_refused("{type: R, active: true, d: d1}", "{active: true, d: d1}", "{active: true, d: d1}",
                  "legs[0].joints[1].type", "missing field");
  }
  SECTION("joint active flag") {
    check_refused("{type: R, active: true, d: d1}", "{type: R, d: d1}", "{type: R, d: d1}", "legs[0].joints[1].active",
                  "missing field");
  }
  SECTION("legs") {
    const std::string text =
        "name: x\nplatform: {vertices: [], body: {J: [[1,0,0],[0,1,0],[0,0,1]], ms: [0,0,0], m: 1}}\n";
    const std::string msg = refusal(text);
    CHECK_THAT(msg, Contains("bad.yaml:1: legs: missing field"));
  }
  SECTION("name") { check_refused("name: mepam\n", "", "gravity:", "name", "missing field"); }
}

TEST_CASE("refused: wrong shapes", "[mechanism][errors]") {
  SECTION("J not 3x3") {
    check_refused("{J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],",
                  "{J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0]],", "[[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0]]",
                  "legs[0].bodies[0].J", "3x3");
  }
  SECTION("J row of 2") {
    check_refused("[0, 196.5e-6, 0], [-0.7160e-6", "[0, 196.5e-6], [-0.7160e-6", "{J: [[2.851e-6",
                  "legs[0].bodies[0].J[1]", "3x3");
  }
  SECTION("ms not a 3-vector") {
    check_refused("ms: [0.0021, 0, -5.913e-6]", "ms: [0.0021, 0]", "ms: [0.0021, 0]", "legs[0].bodies[0].ms",
                  "3-vector");
  }
  SECTION("ms a scalar") {
    check_refused("ms: [0.0021, 0, -5.913e-6]", "ms: 0.0021", "ms: 0.0021", "legs[0].bodies[0].ms", "3-vector");
  }
  SECTION("gravity not a 3-vector") {
    check_refused("gravity: [0, 0, -9.81]", "gravity: [0, -9.81]", "gravity:", "gravity", "3-vector");
  }
  SECTION("a vertex not a 3-vector") {
    check_refused("    - [d3, 0, 0]", "    - [d3, 0]", "    - [d3, 0]", "platform.vertices[0]", "3-vector");
  }
  SECTION("home not 6 numbers") {
    check_refused("home: [0, 0, 0.26, 0, 0, 0]", "home: [0, 0, 0.26]", "home:", "home", "pose");
  }
  SECTION("motors not square of the active count") {
    check_refused("    motors: [[1, 0], [1, 1]]", "    motors: [[1, 0, 0], [1, 1, 0], [0, 0, 1]]",
                  "    motors:", "legs[0].motors", "2x2");
  }
  SECTION("a number given as a sequence") {
    check_refused("m: 0.0415}", "m: [0.0415]}", "m: [0.0415]}", "legs[0].bodies[0].m", "expected a number");
  }
  SECTION("a leg that is not a mapping") {
    check_refused("  - name: \"3\"\n", "  - 3\n  - name: \"3\"\n", "  - 3\n", "legs[2]", "expected a leg");
  }
}

TEST_CASE("refused: undefined names and bad expressions", "[mechanism][errors]") {
  SECTION("undefined name") {
    check_refused("b: wz,", "b: wzz,", "b: wzz", "legs[0].joints[0].b", "unknown name 'wzz'");
  }
  SECTION("a constant that uses a later one") {
    check_refused("  wx: 0 ", "  wx: d1 ", "  wx: d1", "constants.wx", "unknown name 'd1'");
  }
  SECTION("a reserved constant name") {
    check_refused("  d3: 0.052\n", "  d3: 0.052\n  pi: 3\n", "pi: 3", "constants.pi", "reserved");
  }
  SECTION("a disallowed function") {
    check_refused("gamma: pi/2,", "gamma: exp(1),", "exp(1)", "legs[0].joints[0].gamma", "'exp'");
  }
  SECTION("a^b^c") { check_refused("m: 0.0809", "m: 2^3^2", "m: 2^3^2", "platform.body.m", "parentheses"); }
  SECTION("trailing garbage") { check_refused("d: d1}", "d: d1 d2}", "d: d1 d2}", "legs[0].joints[1].d", "'d2'"); }
  SECTION("an empty value") { check_refused("r: r1}", "r: }", "r: }", "legs[0].joints[0].r", "expected a number"); }
  SECTION("active not a boolean") {
    check_refused("{type: R, active: true, d: d1}", "{type: R, active: 1, d: d1}", "active: 1",
                  "legs[0].joints[1].active", "true or false");
  }
}

TEST_CASE("refused: the joint variable is given", "[mechanism][errors]") {
  SECTION("theta of a revolute joint") {
    check_refused("{type: R, active: true, d: d1}", "{type: R, active: true, d: d1, theta: 0}", "theta: 0",
                  "legs[0].joints[1].theta", "joint variable");
  }
  SECTION("r of a prismatic joint") {
    check_refused("alpha: pi, d: d2", "alpha: pi, d: d2, r: 0.1", "r: 0.1", "legs[0].joints[2].r", "joint variable");
  }
}

TEST_CASE("refused: bad masses and inertias", "[mechanism][errors]") {
  SECTION("negative mass") {
    check_refused("m: 0.0415}", "m: -0.0415}", "m: -0.0415}", "legs[0].bodies[0].m", "mass must be positive");
  }
  SECTION("zero mass") { check_refused("m: 0.0809", "m: 0", "    m: 0\n", "platform.body.m", "mass must be positive"); }
  SECTION("J not symmetric") {
    check_refused("[-0.7160e-6, 0, 199.0e-6]],", "[-0.9e-6, 0, 199.0e-6]],", "{J: [[2.851e-6", "legs[0].bodies[0].J",
                  "not symmetric");
  }
  SECTION("Jc not positive semi-definite") {
    check_refused("J: [[34.16e-6,", "J: [[-34.16e-6,", "J: [[-34.16e-6", "platform.body.J",
                  "not positive semi-definite");
  }
  SECTION("Jc positive definite but violating the triangle inequality") {
    // Link 3: Jc = diag(130.9, 130.9, 300) 1e-6 once ZZ is raised to 300e-6.
    check_refused("[0, 0, 0.1970e-6]]", "[0, 0, 300e-6]]", "{J: [[524.9e-6", "legs[0].bodies[2].J",
                  "triangle inequality");
  }
  SECTION("J about the origin looks fine but Jc is not: the shift is applied") {
    // Link 3's J is PSD, but with the centre of mass 0.2 m away m |s|^2 exceeds XX.
    check_refused("ms: [0, 0, -3.94e-3]", "ms: [0, 0, -7.88e-3]", "{J: [[524.9e-6", "legs[0].bodies[2].J",
                  "not positive semi-definite");
  }
}

TEST_CASE("check_body on hand-made bodies", "[mechanism]") {
  pkmdyn::body_description point;  // a point mass at (0.1, 0, 0): Jc = 0
  point.m = 2.0;
  point.ms = {0.2, 0, 0};
  point.J = {0, 0, 0, 0, 2.0 * 0.01, 0, 0, 0, 2.0 * 0.01};
  CHECK(pkmdyn::gen::check_body(point).empty());
  pkmdyn::body_description rod = point;  // a thin rod along x: Jc = diag(0, I, I)
  rod.J[4] += 1e-3;
  rod.J[8] += 1e-3;
  CHECK(pkmdyn::gen::check_body(rod).empty());
  pkmdyn::body_description bad = point;
  bad.J[4] += 1e-3;  // diag(0, I, 0) violates the triangle inequality
  CHECK_THAT(pkmdyn::gen::check_body(bad), Contains("triangle"));
  bad.m = 0.0;
  CHECK_THAT(pkmdyn::gen::check_body(bad), Contains("positive"));
}

TEST_CASE("refused: mechanisms outside the supported class", "[mechanism][errors]") {
  SECTION("a leg of two joints") {
    // Block collections are located at their first element.
    check_refused("      - {type: R, active: true, d: d1}\n", "", "      - {type: R, active: true, gamma: pi/2",
                  "legs[0].joints", "exactly 3 joints");
  }
  SECTION("a leg of four joints") {
    check_refused("      - {type: R, active: true, d: d1}\n",
                  "      - {type: R, active: true, d: d1}\n      - {type: R, active: false}\n",
                  "      - {type: R, active: true, gamma: pi/2", "legs[0].joints", "exactly 3 joints");
  }
  SECTION("a joint type other than R and P") {
    check_refused("{type: R, active: true, d: d1}", "{type: U, active: true, d: d1}", "{type: U",
                  "legs[0].joints[1].type", "supported class");
  }
  SECTION("five active joints") {
    // Without motor matrices, so that only the total is wrong.
    std::string text = mepam_text();
    const char* motors = "    motors: [[1, 0], [1, 1]]\n";
    for (auto pos = text.find(motors); pos != std::string::npos; pos = text.find(motors)) {
      text.erase(pos, std::strlen(motors));
    }
    text.replace(text.find("{type: R, active: true, d: d1}"), 30, "{type: R, active: false, d: d1}");
    const std::string msg = refusal(text);
    CHECK_THAT(msg, Contains(where(line_of(text, "  - name: \"1\""), "legs")) && Contains("6 active joints") &&
                        Contains("have 5"));
  }
  SECTION("bodies count differs from joints count") {
    check_refused(
        "      - {J: [[524.9e-6, 0, 0], [0, 524.9e-6, 0], [0, 0, 0.1970e-6]],\n         ms: [0, 0, -3.94e-3], m: "
        "0.0394}\n",
        "", "      - {J: [[2.851e-6", "legs[0].bodies", "one body per joint");
  }
  SECTION("vertex count differs from leg count") {
    check_refused("    - [-d3*sin(psi), -d3*cos(psi), 0]\n", "", "    - [d3, 0, 0]", "platform.vertices",
                  "one vertex per leg");
  }
}

TEST_CASE("refused: other value checks", "[mechanism][errors]") {
  SECTION("elbow not +-1") {
    check_refused("    elbow: 1\n", "    elbow: 2\n", "elbow: 2", "legs[0].elbow", "1 or -1");
  }
  SECTION("singular motor matrix") {
    check_refused("    motors: [[1, 0], [1, 1]]", "    motors: [[1, 1], [2, 2]]", "    motors:", "legs[0].motors",
                  "invertible");
  }
  SECTION("range with lo >= hi") {
    check_refused("range: [0.0, 0.25]", "range: [0.25, 0.0]", "range: [0.25", "legs[0].joints[2].range", "lo < hi");
  }
  SECTION("duplicate leg names") {
    check_refused("  - name: \"2\"", "  - name: \"1\"",
                  "  - name: \"1\"\n    elbow: 1\n    motors: [[1, 0], [1, 1]]\n"
                  "    joints:\n      - {type: R, active: true, gamma: 7",
                  "legs[1].name", "used twice");
  }
  SECTION("a name with no letter or digit to make an identifier from (any other name is accepted)") {
    check_refused("name: mepam", "name: \"--\"", "name: \"--\"", "name", "no letter or digit");
    check_refused("name: mepam", "name: \"\"", "name: \"\"", "name", "no letter or digit");
  }
  SECTION("a bad limit") {
    check_refused("  leg_condition: 1e-6", "  leg_condition: 2", "leg_condition: 2", "limits.leg_condition", "(0, 1)");
  }
}

TEST_CASE("refused: file not found, empty file, and the file name in messages", "[mechanism][errors]") {
  const std::string missing = std::string(PKMDYN_SOURCE_DIR) + "/configs/no-such-file.yaml";
  try {
    load_mechanism(missing);
    FAIL("no error");
  } catch (const pkmdyn::input_error& e) {
    CHECK_THAT(e.what(), Contains(missing) && Contains("cannot read"));
  }
  CHECK_THAT(refusal(""), Contains("bad.yaml:1:") && Contains("empty"));
  CHECK_THAT(refusal("# only a comment\n"), Contains("empty"));
  CHECK_THAT(refusal("[1, 2]\n"), Contains("bad.yaml:1:") && Contains("mapping"));

  // load_mechanism names the path it was given.
  const std::string text = mutate("b: wz,", "b: wzz,");
  const std::string path = temp_file("mechanism-test.yaml", text);
  try {
    load_mechanism(path);
    FAIL("no error");
  } catch (const pkmdyn::input_error& e) {
    CHECK_THAT(e.what(), Contains(path + ":" + std::to_string(line_of(text, "b: wzz")) + ": legs[0].joints[0].b: "));
  }
  std::remove(path.c_str());
}

// Found by tests/fuzz (fuzz_config, fuzz_expression; inputs in tests/fuzz/regressions/).
TEST_CASE("fuzz regressions: expensive expressions in a config", "[mechanism][errors][fuzz]") {
  SECTION("an angle that expands to 2^24 terms loads at once, not as an exact multiple of pi") {
    // make_angle expanded (sqrt(2)+sqrt(3))*(sqrt(5)+sqrt(7))*... to look for a multiple of pi: a hang.
    std::ifstream in(std::string(PKMDYN_SOURCE_DIR) +
                     "/tests/fuzz/regressions/fuzz_config/timeout-expand-product-of-sums.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    REQUIRE(s.str().find("(sqrt(2)+sqrt(3))*(sqrt(5)+sqrt(7))") != std::string::npos);
    const auto m = parse_mechanism(s.str(), "fuzz.yaml");
    CHECK_FALSE(m.legs[0].joints[0].gamma.exact);
    CHECK(std::isfinite(m.legs[0].joints[0].gamma.value));
  }
  SECTION("a small product of sums still gives the exact multiple of pi") {
    const auto m = parse_mechanism(mutate("gamma: pi/2,", "gamma: (pi/4 + pi/12)*(1 + 1/2),"), "ok.yaml");
    CHECK(m.legs[0].joints[0].gamma.exact);
    CHECK(m.legs[0].joints[0].gamma.pi_num == 1);
    CHECK(m.legs[0].joints[0].gamma.pi_den == 2);
  }
  SECTION("a power too large to evaluate") {
    check_refused("m: 0.0809", "m: 7^9999999", "m: 7^9999999", "platform.body.m",
                  "bad expression \"7^9999999\": '^' at column 2: the power is too large to evaluate");
  }
  SECTION("zero to a symbolic negative power") {
    check_refused("b: wz,", "b: 0^-sqrt(2),", "b: 0^-sqrt(2)", "legs[0].joints[0].b",
                  "zero raised to a non-positive power");
  }
  SECTION("constants that double at each line") {
    // c_k: c_{k-1} + sin(c_{k-1}) for 40 lines took minutes to evaluate.
    std::string chain = "  c0: sqrt(2)\n";
    for (int k = 1; k < 40; ++k)
      chain += "  c" + std::to_string(k) + ": c" + std::to_string(k - 1) + " + sin(c" + std::to_string(k - 1) + ")\n";
    check_refused("  d3: 0.052\n", "  d3: 0.052\n" + chain, "  c8: ", "constants.c8",
                  "bad expression \"c7 + sin(c7)\": too large: with the named constants it uses (here 'c7' at column "
                  "10) it has more than 1000 terms");
  }
  SECTION("thousands of legs through one YAML alias") {
    std::string legs;
    for (int k = 0; k < 8000; ++k) legs += "  - *L\n";
    const std::string text = mutate("  - name: \"1\"\n    elbow: 1\n", "  - &L\n    elbow: 1\n");
    const std::string big = std::string(text).insert(text.find("  - name: \"2\""), legs);
    const std::string msg = refusal(big);
    INFO("message: " << msg);
    CHECK_THAT(msg, Contains("bad.yaml:") && Contains(": legs[") &&
                        Contains("the file's expressions are too large in all (more than 10000 terms"));
  }
}

TEST_CASE("massless leg bodies and the tip offset", "[mechanism]") {
  const std::string first_body =
      "{J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],\n"
      "         ms: [0.0021, 0, -5.913e-6], m: 0.0415}";
  SECTION("null and {m: 0} load as massless") {
    for (const std::string body : {"null", "{m: 0}", "{J: [[0, 0, 0], [0, 0, 0], [0, 0, 0]], ms: [0, 0, 0], m: 0}"}) {
      INFO(body);
      const auto m = parse_mechanism(mutate(first_body, body), "ok.yaml");
      CHECK(m.legs[0].bodies[0].massless());
      CHECK(m.legs[0].bodies[0].chi() == std::array<double, 10>{});
      CHECK_FALSE(m.legs[1].bodies[0].massless());
    }
  }
  SECTION("m: 0 with an inertia or a first moment is refused") {
    check_refused(first_body, "{J: [[1e-6, 0, 0], [0, 0, 0], [0, 0, 0]], m: 0}", "{J: [[1e-6", "legs[0].bodies[0].J",
                  "massless body (m: 0) must have no inertia");
    check_refused(first_body, "{ms: [0, 0.01, 0], m: 0}", "{ms: [0, 0.01", "legs[0].bodies[0].ms",
                  "massless body (m: 0) must have no first moment");
  }
  SECTION("the platform keeps a positive mass") {
    check_refused("m: 0.0809", "m: 0", "    m: 0\n", "platform.body.m", "mass must be positive");
  }
  SECTION("tip: default zero, expressions allowed, shape checked") {
    CHECK(parse_mechanism(mepam_text(), "ok.yaml").legs[0].tip == std::array<double, 3>{});
    const auto m = parse_mechanism(mutate("    elbow: 1\n", "    elbow: 1\n    tip: [0, 0*wz, 1e-17]\n"), "ok.yaml");
    CHECK(m.legs[0].tip == std::array<double, 3>{});  // 1e-17 snapped like every length
    // A 2R-P leg's vertex is frame 3's origin: it cannot carry a tip.
    check_refused("    elbow: 1\n", "    elbow: 1\n    tip: [0, 0.5*wz, 0]\n", "  - name: \"1\"", "legs[0]",
                  "leg 1 is of no known leg type: not 2R-P (its vertex is frame 3's origin (tip must be [0, 0, 0]))");
    check_refused("    elbow: 1\n", "    elbow: 1\n    tip: [0, 1]\n", "tip: [0, 1]", "legs[0].tip", "expected");
  }
}

TEST_CASE("refused: a centre of mass so far out that the inertia about it overflows", "[mechanism][errors][fuzz]") {
  // Found by fuzzing the CLI's export-mjcf on mutated configs (docs/robustness.md):
  // ms = 1e300 made check_body compare NaN, which passed, and MuJoCo refused
  // the model later with "mass and inertia ... must be larger than mjMINVAL".
  check_refused("ms: [0.0021, 0, -5.913e-6]", "ms: [0.0021, 1e300, -5.913e-6]", "{J: [[2.851e-6, 0, -0.7160e-6]", "legs[0].bodies[0].J",
                "the centre of mass ms / m = (0.0506024, 2.40964e+301, -0.000142482) m is so far from the frame origin "
                "that the inertia about it is not finite");
}
