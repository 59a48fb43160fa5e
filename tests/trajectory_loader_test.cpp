// The trajectory loader: the paper's trajectories load to the built-in ones,
// and bad files are refused with "file:line: key: reason".
#include "pkmdyn/generator/trajectory_loader.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pkmdyn/errors.hpp"

using Catch::Contains;
using pkmdyn::gen::load_trajectory;
using pkmdyn::gen::parse_trajectory;

namespace {

std::string data(const std::string& name) { return std::string(PKMDYN_SOURCE_DIR) + "/tests/data/configs/" + name; }

const std::string good =
    "trajectory:\n"                                        // 1
    "  duration: 10\n"                                     // 2
    "  samples: 201\n"                                     // 3
    "  offset:    [0, 0, 0.26, 0, 0, 0]\n"                 // 4
    "  amplitude: [0.05, 0.04, 0.07, pi/4, pi/6, pi/5]\n"  // 5
    "  n:         [6, 4, 4, 4, 2, 6]\n"                    // 6
    "  phase:     [0, 0, 3*pi/2, 0, 0, 0]\n";              // 7

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = good;
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

std::string refusal(const std::string& text) {
  try {
    parse_trajectory(text, "traj.yaml");
  } catch (const pkmdyn::input_error& e) {
    return e.what();
  }
  return "";
}

void same_trajectory(const pkmdyn::trajectory_description& a, const pkmdyn::trajectory_description& b) {
  CHECK(a.duration == b.duration);
  CHECK(a.samples == b.samples);
  for (int k = 0; k < 6; ++k) {
    INFO("coordinate " << k);
    CHECK(a.offset[k] == b.offset[k]);
    CHECK(a.amplitude[k] == Approx(b.amplitude[k]).epsilon(1e-15));
    CHECK(a.n[k] == b.n[k]);
    CHECK(a.phase[k] == Approx(b.phase[k]).epsilon(1e-15));
  }
}

}  // namespace

TEST_CASE("the paper's trajectories load", "[trajectory]") {
  same_trajectory(load_trajectory(data("trajectory_paper_a.yaml")), pkmdyn::paper_trajectory('A'));
  same_trajectory(load_trajectory(data("trajectory_paper_b.yaml")), pkmdyn::paper_trajectory('B'));
  const auto tr = parse_trajectory(good, "traj.yaml");
  CHECK(tr.time(200) == 10.0);
  CHECK(tr.amplitude[3] == 0.78539816339744831);
  CHECK(parse_trajectory(replaced("samples: 201", "samples: 2"), "t").samples == 2);
  CHECK(parse_trajectory(replaced("duration: 10", "duration: 2.5e1"), "t").duration == 25.0);
  CHECK(parse_trajectory(replaced("samples: 201", "samples: 2e2+1"), "t").samples == 201);
}

TEST_CASE("refused trajectories", "[trajectory][errors]") {
  SECTION("duration not positive") {
    CHECK_THAT(refusal(replaced("duration: 10", "duration: 0")),
               Contains("traj.yaml:2: trajectory.duration: ") && Contains("positive"));
    CHECK_THAT(refusal(replaced("duration: 10", "duration: -1")), Contains("traj.yaml:2: trajectory.duration: "));
  }
  SECTION("samples below 2") {
    CHECK_THAT(refusal(replaced("samples: 201", "samples: 1")),
               Contains("traj.yaml:3: trajectory.samples: ") && Contains("at least 2"));
  }
  SECTION("samples not an integer") {
    CHECK_THAT(refusal(replaced("samples: 201", "samples: 2.5")),
               Contains("traj.yaml:3: trajectory.samples: ") && Contains("integer"));
    CHECK_THAT(refusal(replaced("samples: 201", "samples: 1e12")), Contains("traj.yaml:3: trajectory.samples: "));
  }
  SECTION("a vector of 5") {
    CHECK_THAT(refusal(replaced("[0.05, 0.04, 0.07, pi/4, pi/6, pi/5]", "[0.05, 0.04, 0.07, pi/4, pi/6]")),
               Contains("traj.yaml:5: trajectory.amplitude: ") && Contains("6 numbers"));
  }
  SECTION("a bad expression") {
    CHECK_THAT(refusal(replaced("3*pi/2", "3*pi/2^2^2")),
               Contains("traj.yaml:7: trajectory.phase[2]: ") && Contains("parentheses"));
    // Quoted: a flow sequence splits at commas.
    CHECK_THAT(refusal(replaced("pi/4", "'atan2(1, 1)'")),
               Contains("traj.yaml:5: trajectory.amplitude[3]: ") && Contains("'atan2'"));
  }
  SECTION("no constants in a trajectory") {
    CHECK_THAT(refusal(replaced("0.26", "wz")),
               Contains("traj.yaml:4: trajectory.offset[2]: ") && Contains("unknown name 'wz'"));
  }
  SECTION("unknown keys") {
    CHECK_THAT(refusal(replaced("  samples: 201\n", "  samples: 201\n  speed: 3\n")),
               Contains("traj.yaml:4: trajectory.speed: unknown key"));
    CHECK_THAT(refusal(good + "extra: 1\n"), Contains("traj.yaml:8: extra: unknown key"));
  }
  SECTION("missing fields") {
    CHECK_THAT(refusal(replaced("  n:         [6, 4, 4, 4, 2, 6]\n", "")),
               Contains("traj.yaml:2: trajectory.n: missing field"));
    CHECK_THAT(refusal("other: 1\n"), Contains("traj.yaml:1: other: unknown key"));
    CHECK_THAT(refusal("# nothing\n"), Contains("traj.yaml:1: ") && Contains("empty"));
    CHECK_THAT(refusal("trajectory: 3\n"), Contains("traj.yaml:1: trajectory: ") && Contains("mapping"));
  }
  SECTION("YAML syntax error") {
    CHECK_THAT(refusal(replaced("[6, 4, 4, 4, 2, 6]", "[6, 4, 4, 4, 2, 6")),
               Contains("traj.yaml:7: YAML syntax error"));
  }
  SECTION("file not found, and the path in messages") {
    const std::string missing = data("no-such-trajectory.yaml");
    CHECK_THROWS_WITH(load_trajectory(missing), Contains(missing) && Contains("cannot read"));
    const std::string path = (std::filesystem::temp_directory_path() / "pkmdyn-trajectory-test.yaml").string();
    std::ofstream(path) << replaced("duration: 10", "duration: 0");
    CHECK_THROWS_WITH(load_trajectory(path), Contains(path + ":2: trajectory.duration: "));
    std::remove(path.c_str());
  }
}

// Found by tests/fuzz (fuzz_expression; inputs in tests/fuzz/regressions/fuzz_expression).
TEST_CASE("fuzz regressions: powers too large to evaluate", "[trajectory][errors][fuzz]") {
  CHECK_THAT(refusal(replaced("duration: 10", "duration: 077775333770577^05555755")),
             Contains("traj.yaml:2: trajectory.duration: ") && Contains("'^' at column 16: the power is too large"));
  CHECK_THAT(refusal(replaced("samples: 201", "samples: 2^(pi*10^300)")),
             Contains("traj.yaml:3: trajectory.samples: ") && Contains("too large to evaluate"));
  CHECK_THAT(refusal(replaced("3*pi/2", "0^-pi")),
             Contains("traj.yaml:7: trajectory.phase[2]: ") && Contains("zero raised to a non-positive power"));
}
