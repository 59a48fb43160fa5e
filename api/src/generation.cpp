// api::generate and the base-parameter texts of `pkmdyn baseparams`.
#include <algorithm>
#include <sstream>

#include "pkmdyn/api.hpp"
#include "pkmdyn/generator/base_params.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/regressor.hpp"
#include "pkmdyn/io/csv.hpp"

namespace pkmdyn::api {

using io::number_text;

namespace {
// A number as an ostream prints it by default (6 significant digits).
std::string short_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

gen::generation generate(const mechanism& m, const gen::progress_callback& progress) {
  const gen::base_placement* base = nullptr;
  try {
    base = &m.base_placement();
  } catch (const input_error& e) {
    if (progress) progress(std::string("no base-parameter models: ") + e.what());
  }
  return gen::generate(m.description(), base, progress);
}

std::string base_parameters_json(const mechanism& m) {
  const gen::base_parameter_set set = gen::base_parameters_by_rules(m.description());
  const gen::rank_report rank = gen::check_minimality(m.description(), set);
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
       ", \"reconstruction_error\": " + number_text(rank.reconstruction_error) +
       ", \"shared_legs_rank\": " + std::to_string(rank.shared_legs_rank) + ", \"singular_values\": [";
  for (std::size_t k = 0; k < rank.singular_values.size(); ++k)
    s += (k ? ", " : "") + number_text(rank.singular_values[k]);
  return s + "]}}\n";
}

std::string base_parameters_markdown(const mechanism& m) {
  const gen::base_parameter_set set = gen::base_parameters_by_rules(m.description());
  const gen::rank_report rank = gen::check_minimality(m.description(), set);
  std::string s = "# Base inertial parameters: " + m.name() + "\n\n| # | name | expression | value | rule |\n|---:|---|---|---:|---|\n";
  for (std::size_t k = 0; k < set.parameters.size(); ++k) {
    const auto& p = set.parameters[k];
    s += "| " + std::to_string(k + 1) + " | " + p.name + " | `" + p.expression_text + "` | " + number_text(p.value) +
         " | " + p.rule + " |\n";
  }
  if (!set.geometry.empty()) {
    s += "\nGeometry symbols (dj_i: d of joint j of leg i; bx_i..bz_i: vertex i in P):";
    for (const auto& g : set.geometry) s += " " + g.symbol.get_name() + " = " + number_text(g.value);
    s += "\n";
  }
  s += "\n" + std::to_string(set.parameters.size()) + " base parameters of " +
       std::to_string(set.standard_names.size()) + " standard ones.\n\n## Numeric rank test (Gautier 1991)\n\n" +
       "Standard regressor stacked over " + std::to_string(rank.states) +
       " random states of the trajectory family, columns scaled to unit norm: numeric rank " +
       std::to_string(rank.numeric_rank) + " at sigma_i < " + short_text(rank.tolerance) + " sigma_max.\n" +
       "Base regressor times the grouping matrix reproduces the full regressor to " +
       short_text(rank.reconstruction_error) + " (relative).\n" +
       (rank.shared_legs_rank > 0
            ? "With one inertial parameter set shared by every leg (each leg parameter's columns summed over the "
              "legs), the numeric rank is " + std::to_string(rank.shared_legs_rank) + ".\n"
            : std::string()) +
       "\nSingular values around the gap:\n\n";
  const int n = static_cast<int>(rank.singular_values.size());
  for (int k = std::max(0, rank.numeric_rank - 3); k < std::min(n, rank.numeric_rank + 3); ++k)
    s += "- sigma_" + std::to_string(k + 1) + " = " + number_text(rank.singular_values[k]) + "\n";
  for (const auto& note : set.notes) s += "\nNote: " + note + "\n";
  return s;
}

}  // namespace pkmdyn::api
