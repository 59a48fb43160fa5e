// `pkmdyn export-mjcf`: the exported MJCF is the tests' MuJoCo reference model,
// assembled at the home pose. The binary's output is loaded back with MuJoCo
// from a file, as a user would, and checked: the body masses are the config's,
// qpos0 is the assembled home pose, and the loops close (equality rows of
// efc_pos near zero after mj_forward, each leg tip on its vertex), while they
// are not vacuous (a perturbed leg violates its loop) and survive simulation.
// Without a home pose it is assembled at the automatic reference pose
// (gen::automatic_reference_pose, where the thresholds are taken), and closes there. Bad input (unreachable home, missing output directory) writes nothing.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/reference_pose.hpp"
#include "pkmdyn/reference_mujoco.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;
using pkmdyn::test::cli_result;
using pkmdyn::test::run_pkmdyn;
using pkmdyn::test::scratch_dir;
using pkmdyn::test::slurp;

namespace {

const std::string config_path = std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml";

struct loaded_model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit loaded_model(const fs::path& xml) {
    char error[1024] = "";
    m = mj_loadXML(xml.c_str(), nullptr, error, sizeof error);
    INFO("MuJoCo: " << error);
    REQUIRE(m != nullptr);
    d = mj_makeData(m);
    REQUIRE(d != nullptr);
  }
  ~loaded_model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  loaded_model(const loaded_model&) = delete;
  loaded_model& operator=(const loaded_model&) = delete;

  int id(int type, const std::string& name) const {
    const int i = mj_name2id(m, type, name.c_str());
    INFO(name);
    REQUIRE(i >= 0);
    return i;
  }
  // Equality rows of efc_pos: count and largest magnitude.
  double max_equality_violation(int* rows = nullptr) const {
    double worst = 0.0;
    int n = 0;
    for (int r = 0; r < d->nefc; ++r) {
      if (d->efc_type[r] != mjCNSTR_EQUALITY) continue;
      ++n;
      worst = std::max(worst, std::abs(d->efc_pos[r]));
    }
    if (rows) *rows = n;
    return worst;
  }
  double tip_gap(std::size_t leg) const {
    const std::string n = std::to_string(leg + 1);
    const int tip = id(mjOBJ_SITE, "leg" + n + "_tip");
    const int vertex = id(mjOBJ_SITE, "vertex" + n);
    double s = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = d->site_xpos[3 * tip + k] - d->site_xpos[3 * vertex + k];
      s += e * e;
    }
    return std::sqrt(s);
  }
};

}  // namespace

TEST_CASE("export-mjcf writes the assembled reference model, and it closes in MuJoCo", "[export_mjcf]") {
  const pkmdyn::mechanism_description mech = pkmdyn::gen::load_mechanism(config_path);
  REQUIRE(mech.home);
  const auto pose = pkmdyn::reference::assemble(mech, *mech.home);
  REQUIRE(pose);

  scratch_dir dir("export_mjcf_test");
  const fs::path xml = dir.path / "mepam.xml";
  const cli_result r = run_pkmdyn("export-mjcf --config '" + config_path + "' --out '" + xml.string() + "'", dir.path);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(xml));
  CHECK(r.out.empty());
  CHECK(r.err.empty());

  // The same model the tests use as their reference.
  const std::string text = slurp(xml);
  CHECK(text == pkmdyn::reference::build_mjcf(mech, pose));
  CHECK(text == pkmdyn::reference::mujoco_reference(mech).mjcf());
  CHECK(text.find("<connect name=\"loop1\" body1=\"platform\" body2=\"leg1_link3\" anchor=\"") != std::string::npos);

  // Without --out (and without --config: the project's configs/mepam.yaml), the same text on stdout.
  const cli_result r2 = run_pkmdyn("export-mjcf", dir.path);
  REQUIRE(r2.code == 0);
  CHECK(r2.out == text);

  loaded_model lm(xml);
  const mjModel* m = lm.m;
  mjData* d = lm.d;
  REQUIRE(m->neq == static_cast<int>(mech.legs.size()));
  REQUIRE(m->nq == static_cast<int>(3 * mech.legs.size() + 7));

  SECTION("body masses are the config's") {
    double total = 0.0;
    for (std::size_t i = 0; i < mech.legs.size(); ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        const int b = lm.id(mjOBJ_BODY, "leg" + std::to_string(i + 1) + "_link" + std::to_string(j + 1));
        INFO("leg " << i + 1 << " body " << j + 1);
        CHECK(m->body_mass[b] == mech.legs[i].bodies[j].m);
        // centre of mass = ms / m, in the body (KK) frame
        for (int k = 0; k < 3; ++k)
          CHECK(m->body_ipos[3 * b + k] == Approx(mech.legs[i].bodies[j].ms[k] / mech.legs[i].bodies[j].m).margin(1e-15));
        total += mech.legs[i].bodies[j].m;
      }
    const int platform = lm.id(mjOBJ_BODY, "platform");
    CHECK(m->body_mass[platform] == mech.platform.m);
    total += mech.platform.m;
    CHECK(mj_getTotalmass(m) == Approx(total).epsilon(1e-15));
  }

  SECTION("qpos0 is the assembled home pose") {
    for (std::size_t i = 0; i < mech.legs.size(); ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        const int jnt = lm.id(mjOBJ_JOINT, "leg" + std::to_string(i + 1) + "_joint" + std::to_string(j + 1));
        CHECK(m->qpos0[m->jnt_qposadr[jnt]] == Approx(pose->q[i][j]).margin(1e-15));
      }
    const int free = lm.id(mjOBJ_JOINT, "platform_free");
    const mjtNum* qp = m->qpos0 + m->jnt_qposadr[free];
    for (int k = 0; k < 3; ++k) CHECK(qp[k] == Approx((*mech.home)[k]).margin(1e-15));
    CHECK(qp[3] == Approx(1.0).margin(1e-15));  // home orientation R = I: unit quaternion
    CHECK(std::abs(qp[4]) + std::abs(qp[5]) + std::abs(qp[6]) < 1e-15);
    // The leg-side anchors MuJoCo derived from qpos0 are the leg tips (link 3 origins).
    for (int e = 0; e < m->neq; ++e) {
      CHECK(m->eq_type[e] == mjEQ_CONNECT);
      const mjtNum* a2 = m->eq_data + mjNEQDATA * e + 3;
      CHECK(std::sqrt(a2[0] * a2[0] + a2[1] * a2[1] + a2[2] * a2[2]) < 1e-9);
    }
  }

  SECTION("the loop constraints close at qpos0") {
    mj_resetData(m, d);
    mj_forward(m, d);
    int rows = 0;
    const double violation = lm.max_equality_violation(&rows);
    CHECK(rows == 3 * static_cast<int>(mech.legs.size()));
    CHECK(violation < 1e-9);
    for (std::size_t i = 0; i < mech.legs.size(); ++i) CHECK(lm.tip_gap(i) < 1e-9);
    // The vertices are where the description puts them: p + R b_i at home (R = I).
    for (std::size_t i = 0; i < mech.legs.size(); ++i) {
      const int v = lm.id(mjOBJ_SITE, "vertex" + std::to_string(i + 1));
      for (int k = 0; k < 3; ++k)
        CHECK(d->site_xpos[3 * v + k] == Approx((*mech.home)[k] + mech.vertices[i][k]).margin(1e-12));
    }
  }

  SECTION("the constraints are not vacuous: a perturbed leg opens its loop") {
    mj_resetData(m, d);
    const int jnt = lm.id(mjOBJ_JOINT, "leg2_joint1");
    d->qpos[m->jnt_qposadr[jnt]] += 0.01;
    mj_forward(m, d);
    CHECK(lm.max_equality_violation() > 1e-4);
    CHECK(lm.tip_gap(1) > 1e-4);
    CHECK(lm.tip_gap(0) < 1e-9);
  }

  SECTION("it simulates: the mechanism, unactuated, collapses under gravity with its loops held") {
    // MuJoCo's constraints are soft (default solref: time constant 0.02 s), so a
    // fast collapse opens the loops by millimetres; a stiffer time constant, as a
    // user would set for accuracy, keeps them within a fraction of a millimetre.
    for (const double timeconst : {0.0, 0.002}) {
      mjModel* mm = mj_copyModel(nullptr, m);
      REQUIRE(mm != nullptr);
      if (timeconst > 0)
        for (int e = 0; e < mm->neq; ++e) mm->eq_solref[mjNREF * e] = timeconst;
      mjData* dd = mj_makeData(mm);
      const int free = mj_name2id(mm, mjOBJ_JOINT, "platform_free");
      const double z0 = dd->qpos[mm->jnt_qposadr[free] + 2];
      double worst = 0.0;
      bool finite = true;
      for (int s = 0; s < 200; ++s) {  // 0.2 s
        mj_step(mm, dd);
        for (int r = 0; r < dd->nefc; ++r)
          if (dd->efc_type[r] == mjCNSTR_EQUALITY) worst = std::max(worst, std::abs(dd->efc_pos[r]));
        for (int k = 0; k < mm->nq; ++k) finite = finite && std::isfinite(dd->qpos[k]);
      }
      const double drop = z0 - dd->qpos[mm->jnt_qposadr[free] + 2];
      mj_deleteData(dd);
      mj_deleteModel(mm);
      INFO("solref time constant " << (timeconst > 0 ? timeconst : 0.02) << " s: max loop violation over 0.2 s "
                                   << worst << " m, platform drop " << drop << " m");
      CHECK(finite);
      CHECK(drop > 0.05);
      CHECK(worst < (timeconst > 0 ? 5e-4 : 0.02));
    }
  }
}

TEST_CASE("export-mjcf without a home pose: assembled at a pose it finds, and closed", "[export_mjcf]") {
  for (const std::string name : {"mepam", "gough-stewart", "hexa"}) {
    const std::string config = std::string(PKMDYN_SOURCE_DIR) + "/configs/" + name + ".yaml";
    scratch_dir dir("export_mjcf_test");
    std::string yaml = slurp(config);
    const auto at = yaml.find("\nhome:");
    REQUIRE(at != std::string::npos);
    yaml.erase(at + 1, yaml.find('\n', at + 1) - at);
    const fs::path cfg = dir.path / "nohome.yaml", xml = dir.path / "nohome.xml";
    std::ofstream(cfg) << yaml;
    const cli_result r = run_pkmdyn("export-mjcf --config '" + cfg.string() + "' --out '" + xml.string() + "'", dir.path);
    INFO(name << ": " << r.err);
    REQUIRE(r.code == 0);
    const auto mech = pkmdyn::gen::load_mechanism(cfg.string());
    REQUIRE(!mech.home);
    const auto automatic = pkmdyn::gen::automatic_reference_pose(mech).pose;
    CHECK(slurp(xml) == pkmdyn::reference::build_mjcf(mech, pkmdyn::reference::assemble(mech, automatic)));
    loaded_model lm(xml);
    REQUIRE(lm.m->neq == static_cast<int>(mech.legs.size()));
    mj_resetData(lm.m, lm.d);
    mj_forward(lm.m, lm.d);
    CHECK(lm.max_equality_violation() < 1e-9);
    for (std::size_t i = 0; i < mech.legs.size(); ++i) CHECK(lm.tip_gap(i) < 1e-9);
  }
}

TEST_CASE("export-mjcf of the shipped 6-DOF robots: loads in MuJoCo, its loops closed at home", "[export_mjcf]") {
  for (const std::string name : {"gough-stewart", "hexa"}) {
    const std::string config = std::string(PKMDYN_SOURCE_DIR) + "/configs/" + name + ".yaml";
    scratch_dir dir("export_mjcf_test");
    const fs::path xml = dir.path / (name + ".xml");
    const cli_result r = run_pkmdyn("export-mjcf --config '" + config + "' --out '" + xml.string() + "'", dir.path);
    INFO(name << ": " << r.err);
    REQUIRE(r.code == 0);
    const auto mech = pkmdyn::gen::load_mechanism(config);
    loaded_model lm(xml);
    REQUIRE(lm.m->neq == static_cast<int>(mech.legs.size()));
    mj_resetData(lm.m, lm.d);
    mj_forward(lm.m, lm.d);
    int rows = 0;
    CHECK(lm.max_equality_violation(&rows) < 1e-9);
    CHECK(rows == 3 * static_cast<int>(mech.legs.size()));
    for (std::size_t i = 0; i < mech.legs.size(); ++i) {
      CHECK(lm.tip_gap(i) < 1e-9);
      const int v = lm.id(mjOBJ_SITE, "vertex" + std::to_string(i + 1));
      for (int k = 0; k < 3; ++k)
        CHECK(lm.d->site_xpos[3 * v + k] == Approx((*mech.home)[k] + mech.vertices[i][k]).margin(1e-12));
    }
  }
}

TEST_CASE("export-mjcf refuses bad input and writes nothing", "[export_mjcf]") {
  scratch_dir dir("export_mjcf_test");
  const fs::path xml = dir.path / "out.xml";
  cli_result r;

  SECTION("an unreachable home pose") {
    std::string yaml = slurp(config_path);
    const std::string from = "home: [0, 0, 0.26, 0, 0, 0]";
    const auto at = yaml.find(from);
    REQUIRE(at != std::string::npos);
    yaml.replace(at, from.size(), "home: [0, 0, 2.0, 0, 0, 0]");
    const fs::path cfg = dir.path / "far.yaml";
    std::ofstream(cfg) << yaml;
    r = run_pkmdyn("export-mjcf --config '" + cfg.string() + "' --out '" + xml.string() + "'", dir.path);
    const std::string& err = r.err;
    INFO(err);
    CHECK(r.code != 0);
    CHECK(err.find("home") != std::string::npos);
  }

  SECTION("an output directory that does not exist") {
    const fs::path missing = dir.path / "no" / "such" / "out.xml";
    r = run_pkmdyn("export-mjcf --out '" + missing.string() + "'", dir.path);
    CHECK(r.code == 2);
    CHECK(r.err.find("does not exist") != std::string::npos);
    CHECK(!fs::exists(missing));
  }

  CHECK(!fs::exists(xml));
  CHECK(r.out.empty());
  // No temporary file left behind either.
  for (const auto& e : fs::directory_iterator(dir.path))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}
