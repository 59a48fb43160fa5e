// The pkmdyn command line end to end (tools/pkmdyn): simulate, torques --noise,
// identify --plot; and bad input, one kind per case, each refused with a
// message that names what is wrong, a nonzero exit code, and no file written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "support/cli.hpp"

using pkmdyn::test::run_pkmdyn;
using pkmdyn::test::scratch_dir;
namespace fs = std::filesystem;

namespace {

bool is_png(const fs::path& p) { return fs::exists(p) && pkmdyn::test::slurp(p).rfind("\x89PNG", 0) == 0; }

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// A refused command, run from an empty scratch directory with `--out out.csv`
// there: a normal exit with `code` (2 for bad input; a signal fails), exactly
// `message` on stderr, and the directory still empty.
void check_refused(const std::string& args, const std::string& message, int code = 2) {
  scratch_dir dir("cli_refused");
  const auto r = pkmdyn::test::run_pkmdyn_from(args + " --out out.csv", dir.path, dir.path);
  INFO(args);
  CHECK(r.code == code);
  CHECK(r.err == message);
  CHECK(r.out.empty());
  CHECK(dir.entries() == 0);
}

std::string source(const std::string& path) { return std::string(PKMDYN_SOURCE_DIR) + "/" + path; }

}  // namespace

TEST_CASE("simulate writes the tracking error and the torques, and its plot", "[cli][simulate]") {
  scratch_dir dir("cli_simulate");
  const auto csv = dir.path / "sim.csv", png = dir.path / "sim.png";
  const auto r = run_pkmdyn("simulate --paper B --controller computed-torque --offset 0.002,0,0,0,0,0.01 --duration 0.6 "
                            "--out '" + csv.string() + "' --plot '" + png.string() + "'",
                            dir.path);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string text = pkmdyn::test::slurp(csv);
  CHECK(first_line(text) ==
        "t,px,py,pz,phi1,phi2,phi3,e_px,e_py,e_pz,e_rx,e_ry,e_rz,beta_1a,beta_1b,beta_2a,beta_2b,beta_3a,beta_3b,"
        "lambda_1a,lambda_1b,lambda_2a,lambda_2b,lambda_3a,lambda_3b,tau_1a,tau_1b,tau_2a,tau_2b,tau_3a,tau_3b,"
        "dgm_iterations,status");
  // 0.6 s at 1 ms: 601 samples and the header.
  CHECK(std::count(text.begin(), text.end(), '\n') == 602);
  // The first sample starts 2 mm off in x; the last one is back on the trajectory.
  const std::string row1 = text.substr(text.find('\n') + 1);
  auto cell = [](const std::string& row, int k) {
    std::size_t at = 0;
    for (int i = 0; i < k; ++i) at = row.find(',', at) + 1;
    return std::stod(row.substr(at, row.find(',', at) - at));
  };
  CHECK(cell(row1, 7) == Approx(0.002).margin(1e-12));
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  CHECK(std::fabs(cell(last, 7)) < 1e-4);
  CHECK(is_png(png));
}

TEST_CASE("open-loop simulate --paper A leaves the workspace: the samples up to the stop, its reason, exit 4",
          "[cli][simulate]") {
  scratch_dir dir("cli_stop");
  const auto r = pkmdyn::test::run_pkmdyn_from("simulate --paper A --out a.csv --plot a.png", dir.path, dir.path);
  INFO(r.err);
  CHECK(r.code == 4);
  const std::string text = pkmdyn::test::slurp(dir.path / "a.csv");
  const auto rows = std::count(text.begin(), text.end(), '\n') - 1;
  // The drift without feedback takes the platform out in about 2.9 s (of 10), at 1 ms steps.
  CHECK(rows > 2000);
  CHECK(rows < 10001);
  CHECK(r.err.rfind("pkmdyn: simulation stopped early after " + std::to_string(rows) + " samples (written; the last "
                    "has status ", 0) == 0);
  CHECK(r.err.find("): t = ") != std::string::npos);
  // Every row but the last has status 0; the last one the reason's code, as the message says.
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  const std::string status = last.substr(last.rfind(',') + 1, last.size() - last.rfind(',') - 2);
  CHECK(status != "0");
  CHECK(r.err.find("status " + status + "): ") != std::string::npos);
  CHECK(text.find(",0\n") != std::string::npos);
  CHECK(is_png(dir.path / "a.png"));
}

TEST_CASE("torques --noise is seeded and touches only tau", "[cli][torques]") {
  scratch_dir dir("cli_noise");
  auto run = [&](const std::string& extra) {
    const auto r = run_pkmdyn("torques --paper A --samples 21 " + extra, dir.path);
    INFO(r.err);
    REQUIRE(r.code == 0);
    return r.out;
  };
  const std::string clean = run(""), a = run("--noise 0.01 --seed 3"), b = run("--noise 0.01 --seed 3"),
                    c = run("--noise 0.01 --seed 4");
  CHECK(a == b);
  CHECK(a != c);
  CHECK(a != clean);
  // Columns before tau_1a are unchanged.
  const std::size_t tau = std::string(first_line(clean)).find("tau_1a");
  REQUIRE(tau != std::string::npos);
  const int columns_before = static_cast<int>(std::count(clean.begin(), clean.begin() + tau, ','));
  auto prefix = [&](const std::string& text, std::size_t line_start) {
    std::size_t at = line_start;
    for (int i = 0; i < columns_before; ++i) at = text.find(',', at) + 1;
    return text.substr(line_start, at - line_start);
  };
  const std::size_t l1 = clean.find('\n') + 1, m1 = a.find('\n') + 1;
  CHECK(prefix(clean, l1) == prefix(a, m1));
}

TEST_CASE("identify --plot draws the estimates", "[cli][identify]") {
  scratch_dir dir("cli_identify");
  const auto data = dir.path / "tau.csv", png = dir.path / "id.png";
  REQUIRE(run_pkmdyn("torques --trajectory configs/trajectories/excitation.yaml --samples 201 --params base --noise "
                     "0.01 --out '" + data.string() + "'",
                     dir.path)
              .code == 0);
  const auto r = run_pkmdyn("identify --data '" + data.string() +
                                "' --trajectory configs/trajectories/excitation.yaml --plot '" + png.string() + "'",
                            dir.path);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("ZZR1_1") != std::string::npos);
  CHECK(is_png(png));
}

TEST_CASE("bad input is refused with a message that names it and nothing is written", "[cli][errors]") {
  SECTION("simulate: a step that is not positive") {
    check_refused("simulate --paper A --dt 0", "pkmdyn: --dt: expected 0 < dt <= duration (10 s), got 0\n");
  }
  SECTION("simulate: a step longer than the simulation") {
    check_refused("simulate --paper A --dt 2 --duration 1",
                  "pkmdyn: --dt: expected 0 < dt <= duration (1 s), got 2\n");
  }
  SECTION("simulate: an offset with five numbers") {
    check_refused("simulate --paper A --offset 0,0,0,0,0",
                  "pkmdyn: --offset: expected 6 comma-separated numbers (dpx,dpy,dpz,dphi1,dphi2,dphi3), got 5\n");
  }
  SECTION("simulate: an offset that is not a number") {
    check_refused("simulate --paper A --offset 0,0,x,0,0,0", "pkmdyn: --offset: entry 3 'x' is not a finite number\n");
  }
  SECTION("simulate: negative gains") {
    check_refused("simulate --paper A --controller computed-torque --kp -1",
                  "pkmdyn: --kp, --kd: expected finite gains >= 0\n");
  }
  SECTION("simulate: an unknown controller (a flag CLI11 checks)") {
    check_refused("simulate --paper A --controller pid",
                  "--controller: pid not in {none,computed-torque}\nRun with --help for more information.\n");
  }
  SECTION("simulate: a start the legs cannot reach is a kinematic failure (3), naming the leg") {
    // One metre above the trajectory's start is beyond every leg's reach; the runtime names the first leg.
    check_refused("simulate --paper A --offset 0,0,1,0,0,0",
                  "pkmdyn: initial pose (t = 0 s, with --offset): leg 1: pose unreachable: the vertex is out of the "
                  "2R-P leg's reach (a cosine of 29.9595 would be needed).\n",
                  3);
  }
  SECTION("torques: negative noise") {
    check_refused("torques --paper A --noise -0.1", "pkmdyn: --noise: expected a fraction >= 0, got -0.1\n");
  }
  SECTION("torques: both trajectory sources") {
    check_refused("torques --paper A --trajectory " + source("configs/trajectories/excitation.yaml"),
                  "pkmdyn: give exactly one of --trajectory FILE and --paper A|B\n");
  }
  SECTION("torques: an unknown paper trajectory") {
    check_refused("torques --paper C", "pkmdyn: --paper: expected A or B, got 'C'\n");
  }
  SECTION("torques: a missing config file") {
    check_refused("torques --paper A --config no/such.yaml",
                  "pkmdyn: no/such.yaml: cannot read file: No such file or directory\n");
  }
  SECTION("torques: too few samples") {
    check_refused("torques --paper A --samples 1", "pkmdyn: --samples: at least 2, got 1\n");
  }
  SECTION("identify: a data file that does not exist") {
    check_refused("identify --paper A --data no/such.csv", "pkmdyn: no/such.csv: cannot open the data file\n");
  }
  SECTION("an output directory that does not exist") {
    scratch_dir dir("cli_missing_dir");
    const auto r = pkmdyn::test::run_pkmdyn_from("torques --paper A --out missing/t.csv", dir.path, dir.path);
    CHECK(r.code == 2);
    CHECK(r.err == "pkmdyn: missing/t.csv: directory missing does not exist\n");
    CHECK(dir.entries() == 0);
  }
}
