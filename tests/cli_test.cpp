// The pkmdyn command line end to end (tools/pkmdyn): simulate, torques --noise,
// identify --plot; and bad input, one kind per case, each refused with a
// message that names what is wrong, a nonzero exit code, and no file written.
#include <catch2/catch.hpp>

#include <string>

#include "support/cli.hpp"

using pkmdyn::test::run_pkmdyn;
using pkmdyn::test::scratch_dir;
namespace fs = std::filesystem;

namespace {

bool is_png(const fs::path& p) { return fs::exists(p) && pkmdyn::test::slurp(p).rfind("\x89PNG", 0) == 0; }

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// A refused command: nonzero exit, the message contains `what`, nothing in `dir`.
void check_refused(const std::string& args, const std::string& what) {
  scratch_dir dir("cli_refused");
  const auto r = run_pkmdyn(args + " --out '" + (dir.path / "out.csv").string() + "'", dir.path);
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.code != 0);
  CHECK(r.err.find(what) != std::string::npos);
  CHECK(dir.entries() == 0);
}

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
        "dgm_iterations");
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
  SECTION("simulate: a step that is not positive") { check_refused("simulate --paper A --dt 0", "--dt"); }
  SECTION("simulate: a step longer than the simulation") {
    check_refused("simulate --paper A --dt 2 --duration 1", "--dt");
  }
  SECTION("simulate: an offset with five numbers") {
    check_refused("simulate --paper A --offset 0,0,0,0,0", "--offset: expected 6");
  }
  SECTION("simulate: an offset that is not a number") {
    check_refused("simulate --paper A --offset 0,0,x,0,0,0", "entry 3 'x'");
  }
  SECTION("simulate: negative gains") {
    check_refused("simulate --paper A --controller computed-torque --kp -1", "--kp");
  }
  SECTION("simulate: an unknown controller") { check_refused("simulate --paper A --controller pid", "--controller"); }
  SECTION("simulate: a start the legs cannot reach") {
    check_refused("simulate --paper A --offset 0,0,1,0,0,0", "initial pose");
  }
  SECTION("torques: negative noise") { check_refused("torques --paper A --noise -0.1", "--noise"); }
  SECTION("torques: both trajectory sources") {
    check_refused("torques --paper A --trajectory configs/trajectories/excitation.yaml", "exactly one of");
  }
  SECTION("torques: an unknown paper trajectory") { check_refused("torques --paper C", "--paper"); }
  SECTION("torques: a missing config file") { check_refused("torques --paper A --config no/such.yaml", "no/such.yaml"); }
  SECTION("torques: too few samples") { check_refused("torques --paper A --samples 1", "--samples"); }
  SECTION("identify: a data file that does not exist") {
    check_refused("identify --paper A --data no/such.csv", "no/such.csv");
  }
  SECTION("an output directory that does not exist") {
    scratch_dir dir("cli_missing_dir");
    const auto r = run_pkmdyn("torques --paper A --out '" + (dir.path / "missing" / "t.csv").string() + "'", dir.path);
    CHECK(r.code != 0);
    CHECK(r.err.find("does not exist") != std::string::npos);
    CHECK(dir.entries() == 0);
  }
}
