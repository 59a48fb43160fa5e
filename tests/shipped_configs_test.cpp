// The shipped 6-DOF configs (general-legs.md section 4, and configs/hexa.yaml): `pkmdyn torques` on
// configs/gough-stewart.yaml gives the independent actuator forces of
// tests/data/gough-stewart.csv (a copy of ../shared/data/reference/), and the
// MuJoCo reference (reference/) agrees with both; along the config's own
// trajectory the legs stay inside their range, and pkmdyn and MuJoCo agree.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "pkmdyn/trajectory.hpp"
#include "support/cli.hpp"
#include "support/reference_csv.hpp"

namespace fs = std::filesystem;
using pkmdyn::test::csv_table;
using pkmdyn::test::read_csv;

namespace {

const std::string source = PKMDYN_SOURCE_DIR;

// interfaces.md section 3: max_t |got - ref| / max_t |ref| of one column.
double column_error(const csv_table& got, const csv_table& ref, const std::string& name) {
  REQUIRE(got.rows.size() == ref.rows.size());
  const int g = got.column(name), r = ref.column(name);
  double err = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < ref.rows.size(); ++k) {
    err = std::max(err, std::abs(got.rows[k][g] - ref.rows[k][r]));
    scale = std::max(scale, std::abs(ref.rows[k][r]));
  }
  return err / scale;
}

csv_table torques(const std::string& config, const std::string& trajectory, const std::string& out_name) {
  pkmdyn::test::scratch_dir dir("shipped_configs_test");
  const fs::path out = dir.path / out_name;
  const auto r = pkmdyn::test::run_pkmdyn("torques --config '" + config + "' --trajectory '" + trajectory +
                                              "' --out '" + out.string() + "'",
                                          dir.path);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return read_csv(out.string());
}

// Along a shipped config's own trajectory: `pkmdyn torques` against the MuJoCo
// reference (its own leg states), every joint value and lambda, and the range
// of the active joint `active` (0-based, the same in every leg).
struct own_trajectory {
  double lo = 1e9, hi = -1e9, lambda_error = 0.0;
};
own_trajectory along_own_trajectory(const std::string& name, int active) {
  const std::string config = source + "/configs/" + name + ".yaml";
  const std::string traj = source + "/configs/trajectories/" + name + ".yaml";
  const csv_table got = torques(config, traj, name + "_own.csv");
  const auto mech = pkmdyn::gen::load_mechanism(config);
  const auto tr = pkmdyn::gen::load_trajectory(traj);
  pkmdyn::reference::mujoco_reference mj(mech);
  own_trajectory o;
  double err = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < got.rows.size(); ++k) {
    const auto s = mj.complete_state(pkmdyn::evaluate(tr, got.rows[k][got.column("t")]));
    const auto lambda = mj.inverse_dynamics(s);
    for (int leg = 0; leg < 6; ++leg) {
      const std::string n = std::to_string(leg + 1);
      o.lo = std::min(o.lo, s.legs[leg].q[active]);
      o.hi = std::max(o.hi, s.legs[leg].q[active]);
      for (int j = 0; j < 3; ++j)
        CHECK(got.rows[k][got.column("q" + n + "_" + std::to_string(j + 1))] == Approx(s.legs[leg].q[j]).margin(1e-12));
      err = std::max(err, std::abs(got.rows[k][got.column("lambda" + n + "_" + std::to_string(active + 1))] - lambda[leg]));
      scale = std::max(scale, std::abs(lambda[leg]));
    }
  }
  o.lambda_error = err / scale;
  return o;
}

}  // namespace

TEST_CASE("gough-stewart.yaml: pkmdyn torques = gough-stewart.csv = the MuJoCo reference", "[shipped][gough-stewart]") {
  const std::string config = source + "/configs/gough-stewart.yaml";
  const std::string traj = source + "/tests/data/gough-stewart-traj.yaml";
  const csv_table ref = read_csv(source + "/tests/data/gough-stewart.csv");
  const csv_table got = torques(config, traj, "gs.csv");
  const auto mech = pkmdyn::gen::load_mechanism(config);
  const auto tr = pkmdyn::gen::load_trajectory(traj);
  pkmdyn::reference::mujoco_reference mj(mech);
  double worst_csv = 0.0, worst_mujoco = 0.0;
  for (int leg = 1; leg <= 6; ++leg) {
    const std::string name = "lambda" + std::to_string(leg) + "_3";
    worst_csv = std::max(worst_csv, column_error(got, ref, name));
  }
  // The reference on the same samples, from the platform state alone.
  double err = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < got.rows.size(); ++k) {
    const auto lambda = mj.inverse_dynamics(pkmdyn::evaluate(tr, got.rows[k][got.column("t")]));
    for (int leg = 0; leg < 6; ++leg) {
      const double g = got.rows[k][got.column("lambda" + std::to_string(leg + 1) + "_3")];
      err = std::max(err, std::abs(g - lambda[leg]));
      scale = std::max(scale, std::abs(lambda[leg]));
    }
  }
  worst_mujoco = err / scale;
  std::printf("gough-stewart: pkmdyn torques vs gough-stewart.csv %.2e, vs MuJoCo %.2e (worst lambda column)\n",
              worst_csv, worst_mujoco);
  // The data's program agrees with a second method to 1.7e-15 (its README);
  // expected ~1e-12 when the config is the specified robot (measured 2e-15).
  CHECK(worst_csv < 1e-10);
  CHECK(worst_mujoco < 1e-10);
}

TEST_CASE("gough-stewart trajectory: inside the leg range, and pkmdyn = MuJoCo along it", "[shipped][gough-stewart]") {
  const own_trajectory o = along_own_trajectory("gough-stewart", 2);
  std::printf("gough-stewart own trajectory: leg lengths in [%.4f, %.4f] m, pkmdyn vs MuJoCo %.2e\n", o.lo, o.hi,
              o.lambda_error);
  // The config's comment states [0.41, 0.60] m; the range is [0.30, 0.65].
  CHECK(o.lo > 0.41);
  CHECK(o.hi < 0.60);
  CHECK(o.lambda_error < 1e-10);
}

TEST_CASE("hexa trajectory: cranks inside their range, and pkmdyn torques = MuJoCo along it", "[shipped][hexa]") {
  const own_trajectory o = along_own_trajectory("hexa", 0);
  std::printf("hexa own trajectory: cranks in [%.4f, %.4f] rad, pkmdyn vs MuJoCo %.2e\n", o.lo, o.hi, o.lambda_error);
  CHECK(o.lo > -1.5707963267948966);
  CHECK(o.hi < 1.5707963267948966);
  CHECK(o.lambda_error < 1e-10);
}
