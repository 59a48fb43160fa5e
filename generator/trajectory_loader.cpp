// Trajectory loader: YAML (interfaces.md section 2) -> pkmdyn::trajectory_description.
#include "pkmdyn/generator/trajectory_loader.hpp"

#include <climits>
#include <cmath>
#include <sstream>

#include "pkmdyn/generator/mechanism.hpp"
#include "yaml_fields.hpp"

namespace pkmdyn::gen {

pkmdyn::trajectory_description parse_trajectory(const std::string& yaml_text, const std::string& source_name) {
  const yaml_fields::reader rd(source_name);
  const constant_table no_constants;
  const YAML::Node root = rd.load(yaml_text);
  if (root.IsNull() || !root.IsDefined()) rd.fail_at_line(1, "", "the trajectory file is empty");
  rd.expect_map(root, "", "a trajectory file");
  rd.check_keys(root, "", {"trajectory"});
  const YAML::Node t = rd.require(root, "", "trajectory");
  rd.expect_map(t, "trajectory", "a trajectory");
  rd.check_keys(t, "trajectory", {"duration", "samples", "offset", "amplitude", "n", "phase"});

  pkmdyn::trajectory_description tr;
  const YAML::Node duration = rd.require(t, "trajectory", "duration");
  tr.duration = rd.number(duration, "trajectory.duration", no_constants);
  if (!(tr.duration > 0.0)) {
    std::ostringstream s;
    s << "the duration must be positive, got " << tr.duration;
    rd.fail(duration, "trajectory.duration", s.str());
  }

  const YAML::Node samples = rd.require(t, "trajectory", "samples");
  const double ns = rd.number(samples, "trajectory.samples", no_constants);
  if (ns != std::floor(ns) || ns < 2.0 || ns > static_cast<double>(INT_MAX)) {
    std::ostringstream s;
    s << "expected an integer of at least 2, got " << ns;
    rd.fail(samples, "trajectory.samples", s.str());
  }
  tr.samples = static_cast<int>(ns);

  const char* const what = "6 numbers, one per coordinate [px, py, pz, phi1, phi2, phi3]";
  auto six = [&](const char* key) {
    return rd.vector<6>(rd.require(t, "trajectory", key), std::string("trajectory.") + key, no_constants, what);
  };
  tr.offset = six("offset");
  tr.amplitude = six("amplitude");
  tr.n = six("n");
  tr.phase = six("phase");
  return tr;
}

pkmdyn::trajectory_description load_trajectory(const std::string& path) {
  return parse_trajectory(read_text_file(path), path);
}

}  // namespace pkmdyn::gen
