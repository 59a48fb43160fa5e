// Loading a trajectory of the family of interfaces.md section 2 from YAML.
#pragma once

#include <string>

#include "pkmdyn/trajectory.hpp"

namespace pkmdyn::gen {

// Reads and checks the file. Throws pkmdyn::input_error with
// "<file>:<line>: <key path>: <reason>".
pkmdyn::trajectory_description load_trajectory(const std::string& path);

// Same from YAML text; `source_name` is what messages name.
pkmdyn::trajectory_description parse_trajectory(const std::string& yaml_text, const std::string& source_name);

}  // namespace pkmdyn::gen
