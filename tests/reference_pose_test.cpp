// The singularity guards are on for a config without `home` (issue 13 item 3):
// the thresholds come from an automatic reference pose (generator/reference_pose.hpp),
// which must be reachable and non-singular by the runtime's own criteria.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/generator/reference_pose.hpp"
#include "pkmdyn/kinematics.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/cli.hpp"

using namespace pkmdyn;

namespace {

std::string without_home(const std::string& path) {
  std::ifstream in(std::string(PKMDYN_SOURCE_DIR) + "/" + path);
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::size_t at = text.find("\nhome:");
  REQUIRE(at != std::string::npos);
  text.erase(at + 1, text.find('\n', at + 1) - at);
  return text;
}

mechanism_description load_without_home(const std::string& path) {
  const mechanism_description m = gen::parse_mechanism(without_home(path), path + " (home removed)");
  REQUIRE(!m.home);
  return m;
}

// The runtime's criteria at a pose with B_R_P = I: smallest sigma_min/sigma_max
// over the legs and cond(scaled J_M^-1); throws kinematics_error when the pose
// is unreachable, out of range or singular.
std::pair<double, double> runtime_conditions(const mechanism_description& m, const std::array<double, 6>& pose) {
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const auto q = runtime::inverse_geometry(m, R, Eigen::Vector3d(pose[0], pose[1], pose[2]));
  double sigma = 1.0;
  for (std::size_t i = 0; i < m.legs.size(); ++i)
    sigma = std::min(sigma, runtime::leg_sigma_ratio(m, static_cast<int>(i), q[i]));
  return {sigma, runtime::parallel_condition_number(m, runtime::inverse_manipulator_jacobian(m, R, q))};
}

}  // namespace

TEST_CASE("the automatic reference pose of a config without home is reachable and non-singular", "[reference_pose]") {
  for (const char* path : {"configs/mepam.yaml", "configs/gough-stewart.yaml"}) {
    INFO(path);
    const mechanism_description m = load_without_home(path);
    const gen::reference_pose a = gen::automatic_reference_pose(m);
    INFO("automatic pose p = (" << a.pose[0] << ", " << a.pose[1] << ", " << a.pose[2] << "), " << a.evaluations
                                << " poses tried");
    CHECK(a.pose[3] == 0.0);
    CHECK(a.pose[4] == 0.0);
    CHECK(a.pose[5] == 0.0);
    std::pair<double, double> at_auto;
    REQUIRE_NOTHROW(at_auto = runtime_conditions(m, a.pose));
    CHECK(at_auto.first > m.limits.leg_condition);
    CHECK(at_auto.second < m.limits.parallel_condition);
    // The search maximises the smallest leg condition; the config's own home
    // (B_R_P = I, on the z axis, chosen by a person) may not beat it by much
    // (the grid is coarse and the refinement local: allow 10%).
    const mechanism_description with_home = gen::load_mechanism(path);
    const auto at_home = runtime_conditions(with_home, *with_home.home);
    CHECK(at_auto.first >= 0.9 * at_home.first);
  }
}

TEST_CASE("without home the guards are on: a leg-singular state gets status -2, not 0", "[reference_pose]") {
  const mechanism_description m = load_without_home("configs/mepam.yaml");
  const gen::reference_values ref = gen::compute_reference_values(m);
  REQUIRE(ref.pose);
  CHECK(ref.pose_automatic);
  for (const auto& t : ref.det_threshold) CHECK(t.value > 0.0);
  for (const auto& t : ref.pivots.threshold) CHECK(t.value > 0.0);
  CHECK(ref.wrench_det_threshold.value > 0.0);
  for (const auto& t : ref.inertia_threshold) CHECK(t.value > 0.0);

  // A state of MEPaM's home pose with leg 1's planar pair stretched out
  // (beta_1b = 0: both links aligned), where J_31 loses rank.
  const platform_state home = platform_state_from_coordinates(pose_coordinates{{0, 0, 0.26, 0, 0, 0}, {}, {}});
  const mechanism_state st = runtime::solve_kinematics(m, home);
  std::vector<double> q;
  for (const auto& leg : st.legs) q.insert(q.end(), leg.q.begin(), leg.q.end());
  q[1] = 0.0;
  REQUIRE(runtime::leg_sigma_ratio(m, 0, Eigen::Vector3d(q[0], q[1], q[2])) < m.limits.leg_condition);
  auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
  const std::vector<std::vector<double>> in = {q, std::vector<double>(9, 0.1), std::vector<double>(9, 0.1),
                                               std::vector<double>(home.R.begin(), home.R.end()), v(home.p),
                                               {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, std::vector<double>(6, 0.0)};

  // What a config without home got before: thresholds of 0, which no state fails.
  gen::reference_values zero;
  zero.pivots.length_scale = m.length_scale();
  zero.det_threshold.assign(m.legs.size(), gen::guard_threshold{});
  for (const char* name : {"idm_ki_full", "idm_noc_full"}) {
    INFO(name);
    std::vector<std::vector<double>> out;
    const auto guarded = gen::build_function(m, name, gen::emission_mode::fixed, ref);
    REQUIRE(guarded.ir.inputs.size() == in.size());
    const int status = guarded.ir.evaluate(in, out);
    CHECK((status == -2 || status == -3));
    const auto unguarded = gen::build_function(m, name, gen::emission_mode::fixed, zero);
    CHECK(unguarded.ir.evaluate(in, out) == 0);
  }
}

TEST_CASE("a config with home keeps its home as the reference pose", "[reference_pose]") {
  const mechanism_description m = gen::load_mechanism("configs/mepam.yaml");
  const gen::reference_values ref = gen::compute_reference_values(m);
  REQUIRE(ref.pose);
  CHECK(!ref.pose_automatic);
  CHECK(*ref.pose == *m.home);
}

TEST_CASE("without home and no reachable pose, the config is refused with the reason", "[reference_pose]") {
  // Prismatic ranges [0, 1e-6] m: on the z axis with B_R_P = I every leg's l
  // is r1 - d3 = 0.115 m at any height, so no pose of the grid is in range.
  std::string text = without_home("configs/mepam.yaml");
  for (std::size_t at; (at = text.find("range: [0.0, 0.25]")) != std::string::npos;)
    text.replace(at, 18, "range: [0.0, 1e-6]");
  const mechanism_description m = gen::parse_mechanism(text, "tiny_range.yaml");
  try {
    gen::compute_reference_values(m);
    FAIL("accepted");
  } catch (const input_error& e) {
    CHECK(std::string(e.what()).rfind("tiny_range.yaml: home: missing, and no platform pose with B_R_P = I at x, y = (", 0) == 0);
    CHECK(std::string(e.what()).find("give a home pose") != std::string::npos);
  }
}

TEST_CASE("baseparams and report name the pose that set the thresholds", "[reference_pose][cli]") {
  test::scratch_dir dir("reference_pose_cli");
  const auto config = dir.path / "nohome.yaml";
  std::ofstream(config) << without_home("configs/mepam.yaml");
  const auto home = test::run_pkmdyn("baseparams", dir.path);
  INFO(home.err);
  REQUIRE(home.code == 0);
  CHECK(home.out.find("Thresholds of the singularity guards (statuses -2, -3, -5) from the config's home pose: "
                      "p = (0, 0, 0.26) m, phi = (0, 0, 0) rad.\n") != std::string::npos);
  const auto json = test::run_pkmdyn("baseparams --format json", dir.path);
  const std::string key = "\"thresholds_pose\": {\"source\": \"home\", \"p\": [0, 0, ";
  const std::size_t at = json.out.find(key);
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(json.out.substr(at + key.size())) == 0.26);
  CHECK(json.out.find("], \"phi\": [0, 0, 0]}}", at) != std::string::npos);
  const auto automatic = test::run_pkmdyn("baseparams --config '" + config.string() + "'", dir.path);
  INFO(automatic.err);
  REQUIRE(automatic.code == 0);
  CHECK(automatic.out.find("from the automatic reference pose (the config has no home): p = (") != std::string::npos);
  CHECK(automatic.out.find(") m, B_R_P = I.\n") != std::string::npos);
}
