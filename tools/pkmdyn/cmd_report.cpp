// pkmdyn report: the operation counts of every generated function.
#include <iostream>

#include "cli_common.hpp"
#include "pkmdyn/generator/generate.hpp"

namespace pkmdyn::cli {

namespace {
struct report_options {
  std::string config, format = "md";
};
}  // namespace

void add_report(CLI::App& app) {
  auto opt = std::make_shared<report_options>();
  auto* cmd = app.add_subcommand("report", "print the operation counts of every generated function");
  cmd->add_option("--config", opt->config, "mechanism description (YAML)");
  cmd->add_option("--format", opt->format, "md or json")->check(CLI::IsMember({"md", "json"}))->capture_default_str();
  cmd->callback([opt] {
    const api::mechanism m = load_config(opt->config);
    const gen::generation g = api::generate(m);
    const bool json = opt->format == "json";
    std::cout << with_thresholds_pose(json ? g.files.at("opcounts.json") : g.files.at("report.md"), m, json);
  });
}

}  // namespace pkmdyn::cli
