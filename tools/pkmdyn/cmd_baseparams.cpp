// pkmdyn baseparams: the base inertial parameters, their grouping expressions
// and values, and the numeric rank test of their minimality.
#include <iostream>

#include "cli_common.hpp"

namespace pkmdyn::cli {

namespace {
struct baseparams_options {
  std::string config, format = "md";
};
}  // namespace

void add_baseparams(CLI::App& app) {
  auto opt = std::make_shared<baseparams_options>();
  auto* cmd = app.add_subcommand("baseparams", "base inertial parameters, their expressions, values and rank test");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--format", opt->format, "md or json")->check(CLI::IsMember({"md", "json"}))->capture_default_str();
  cmd->callback([opt] {
    const api::mechanism m = load_config(opt->config);
    const bool json = opt->format == "json";
    std::cout << with_thresholds_pose(json ? api::base_parameters_json(m) : api::base_parameters_markdown(m), m, json);
  });
}

}  // namespace pkmdyn::cli
