// pkmdyn export-mjcf: the MuJoCo model of the mechanism, the same one the tests
// use as their numeric reference (reference::build_mjcf), for viewing and
// simulating it in MuJoCo.
//
// MuJoCo 2.2 derives the leg-side anchor of each `connect` from the pose the
// model is compiled at (qpos0). The model is therefore emitted assembled at the
// config's home pose, or without one at the automatic reference pose the
// thresholds are taken at (gen::automatic_reference_pose, the pose baseparams
// and report name), the legs solved there by the reference: every body placed there (hinge/slide `ref` = the joint values), and
// one `connect` per leg with its platform-side anchor (the vertex, in the
// platform frame) written explicitly. Before anything is written, the
// model is compiled with MuJoCo and every leg tip checked to sit on its vertex.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/reference_pose.hpp"

#ifdef PKMDYN_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include "pkmdyn/reference_mujoco.hpp"
#endif

namespace pkmdyn::cli {

namespace {

struct export_mjcf_options {
  std::string config, out;
};

#ifdef PKMDYN_HAVE_MUJOCO
std::string export_mjcf(const mechanism_description& m) {
  const std::string where = m.source.empty() ? m.name : m.source;
  std::optional<reference::assembled_pose> pose;
  std::string pose_text;
  if (m.home) {
    const auto& h = *m.home;
    pose_text = "home: [";
    for (std::size_t k = 0; k < h.size(); ++k) pose_text += (k ? ", " : "") + number_text(h[k]);
    pose_text += "]";
    pose = reference::assemble(m, h);
    if (!pose)
      throw kinematics_error(kinematic_failure::unreachable, -1,
                             where + ": " + pose_text + ": some leg cannot reach its vertex within its joint ranges");
  } else {
    // Throws input_error naming the config when no pose qualifies.
    const std::array<double, 6> automatic = gen::automatic_reference_pose(m).pose;
    pose_text = gen::describe_reference_pose(automatic, true);
    pose = reference::assemble(m, automatic);
    if (!pose)
      throw kinematics_error(kinematic_failure::unreachable, -1,
                             where + ": " + pose_text + ": the reference cannot assemble every leg there; give a home pose");
  }

  // Compile it and check that the loops close at qpos0: each leg tip on its vertex.
  reference::mujoco_reference ref(m, pose);
  const mjModel* model = ref.model();
  mjData* data = ref.data();
  mj_resetData(model, data);
  mj_forward(model, data);
  for (std::size_t i = 0; i < m.legs.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    const int tip = mj_name2id(model, mjOBJ_SITE, ("leg" + n + "_tip").c_str());
    const int vertex = mj_name2id(model, mjOBJ_SITE, ("vertex" + n).c_str());
    double gap = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = data->site_xpos[3 * tip + k] - data->site_xpos[3 * vertex + k];
      gap += d * d;
    }
    gap = std::sqrt(gap);
    if (!(gap < 1e-9))
      throw kinematics_error(kinematic_failure::unreachable, static_cast<int>(i),
                             where + ": " + pose_text + ": leg " + n + " misses its vertex by " + number_text(gap) +
                                 " m in the assembled model");
  }
  return ref.mjcf();
}
#endif

}  // namespace

void add_export_mjcf(CLI::App& app) {
  auto opt = std::make_shared<export_mjcf_options>();
  auto* cmd = app.add_subcommand("export-mjcf", "MuJoCo model (MJCF) of the mechanism, assembled at its home pose (or one found without a home)");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--out", opt->out, "output MJCF file (default: stdout)");
  cmd->callback([opt] {
#ifdef PKMDYN_HAVE_MUJOCO
    const mechanism_description m = load_config(opt->config).description();
    const std::string xml = export_mjcf(m);
    if (opt->out.empty())
      std::cout << xml;
    else
      write_atomically(opt->out, xml);
#else
    throw input_error("export-mjcf: this pkmdyn was built without MuJoCo (libmujoco-dev)");
#endif
  });
}

}  // namespace pkmdyn::cli
