// pkmdyn baseparams: the base inertial parameters, their grouping expressions
// and values, and the numeric rank test of their minimality.
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/regressor.hpp"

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
    const mechanism_description m = load_config(opt->config.empty() ? default_config() : opt->config);
    const gen::base_parameter_set set = gen::base_parameters_by_rules(m);
    const gen::rank_report rank = gen::check_minimality(m, set);
    if (opt->format == "json") {
      std::string s = "{\"parameters\": [\n";
      for (std::size_t k = 0; k < set.parameters.size(); ++k) {
        const auto& p = set.parameters[k];
        s += "  {\"name\": " + gen::json_string(p.name) + ", \"expression\": " + gen::json_string(p.expression_text) +
             ", \"value\": " + number_text(p.value) + ", \"rule\": " + gen::json_string(p.rule) + "}" +
             (k + 1 < set.parameters.size() ? ",\n" : "\n");
      }
      s += "],\n\"rank\": {\"numeric_rank\": " + std::to_string(rank.numeric_rank) +
           ", \"tolerance\": " + number_text(rank.tolerance) + ", \"states\": " + std::to_string(rank.states) +
           ", \"base_count\": " + std::to_string(set.parameters.size()) +
           ", \"reconstruction_error\": " + number_text(rank.reconstruction_error) + ", \"singular_values\": [";
      for (std::size_t k = 0; k < rank.singular_values.size(); ++k)
        s += (k ? ", " : "") + number_text(rank.singular_values[k]);
      s += "]}}\n";
      std::cout << s;
      return;
    }
    std::cout << "# Base inertial parameters: " << m.name << "\n\n"
              << "| # | name | expression | value | rule |\n|---:|---|---|---:|---|\n";
    for (std::size_t k = 0; k < set.parameters.size(); ++k) {
      const auto& p = set.parameters[k];
      std::cout << "| " << k + 1 << " | " << p.name << " | `" << p.expression_text << "` | " << number_text(p.value) << " | "
                << p.rule << " |\n";
    }
    if (!set.geometry.empty()) {
      std::cout << "\nGeometry symbols (dj_i: d of joint j of leg i; bx_i..bz_i: vertex i in P):";
      for (const auto& g : set.geometry) std::cout << " " << g.symbol.get_name() << " = " << number_text(g.value);
      std::cout << "\n";
    }
    std::cout << "\n" << set.parameters.size() << " base parameters of " << set.standard_names.size()
              << " standard ones.\n\n## Numeric rank test (Gautier 1991)\n\n"
              << "Standard regressor stacked over " << rank.states
              << " random states of the trajectory family, columns scaled to unit norm: numeric rank "
              << rank.numeric_rank << " at sigma_i < " << rank.tolerance << " sigma_max.\n"
              << "Base regressor times the grouping matrix reproduces the full regressor to "
              << rank.reconstruction_error << " (relative).\n\nSingular values around the gap:\n\n";
    const int n = static_cast<int>(rank.singular_values.size());
    for (int k = std::max(0, rank.numeric_rank - 3); k < std::min(n, rank.numeric_rank + 3); ++k)
      std::cout << "- sigma_" << k + 1 << " = " << number_text(rank.singular_values[k]) << "\n";
    for (const auto& note : set.notes) std::cout << "\nNote: " << note << "\n";
  });
}

}  // namespace pkmdyn::cli
