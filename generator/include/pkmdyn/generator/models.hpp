// The catalogue of generated functions: which derivation each name runs, with
// which inputs and outputs, in which mode (interfaces.md section 4).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pkmdyn/description.hpp"
#include "pkmdyn/generator/function_spec.hpp"
#include "pkmdyn/generator/ir.hpp"
#include "pkmdyn/generator/kinematics.hpp"

namespace pkmdyn::gen {

// How the base-parameter models place their parameters: base parameter b
// takes the slot `slot[b]` of the standard vector; every other slot is zero.
struct base_placement {
  std::vector<int> slot;
  std::vector<std::string> names;
  std::vector<double> values;  // the config's base values (K chi), folded in fixed mode
};
struct base_parameter_set;
// The placement of a base parameter set's parameters.
base_placement placement_of(const base_parameter_set& set);

struct model_function {
  std::string name;    // e.g. "idm_ki_full"
  std::string method;  // "ki", "noc", or "" for kinematics
  std::string params;  // "full", "base", or ""
  emission_mode mode = emission_mode::fixed;
  ir_function ir;
};

// Numeric values fixed at generation time: singularity thresholds and the LU
// pivot order, from the reference pose (description.home).
reference_values compute_reference_values(const mechanism_description& m);

// The names this mechanism supports (igm and pipelines need 2R-P legs).
std::vector<std::string> function_names(const mechanism_description& m, bool with_base);

// Derives one function. `base` is needed for *_base functions.
model_function build_function(const mechanism_description& m, const function_spec& spec, const reference_values& ref,
                              const base_placement* base = nullptr);
// The same by name (function_spec::from_name).
model_function build_function(const mechanism_description& m, const std::string& name, emission_mode mode,
                              const reference_values& ref, const base_placement* base = nullptr);

// Motor torques tau = A^-T lambda, leg by leg with the legs' motors matrices.
std::vector<ex> motor_torques(const mechanism_description& m, const std::vector<ex>& lambda);

}  // namespace pkmdyn::gen
