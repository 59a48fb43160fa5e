// The typed description of a generated function (interfaces.md section 4, Names).
#pragma once

#include <string>
#include <vector>

#include "pkmdyn/generator/kk.hpp"

namespace pkmdyn::gen {

// Which function to derive: what it computes (its scope), by which method,
// with which inertial parameter set, emitted in which mode. Its name
// (interfaces.md section 4) follows from these; it is never parsed back in parts.
enum class function_scope { igm, kinematics, jm_lu, idm, idm_dense, idm_lu, inertia, regressor, pipeline, ddm };
enum class function_method { none, ki, noc };
enum class parameter_set { none, full, base };
struct function_spec {
  function_scope scope = function_scope::idm;
  function_method method = function_method::ki;
  parameter_set params = parameter_set::full;
  emission_mode mode = emission_mode::inertia;
  std::string name() const;
  // The spec whose name() is `name` (input_error listing the names when none is).
  static function_spec from_name(const std::string& name, emission_mode mode);
  // Every valid spec in `mode`, in catalogue order.
  static std::vector<function_spec> all(emission_mode mode);
};
const char* method_name(function_method m);   // "ki", "noc", ""
const char* params_name(parameter_set p);     // "full", "base", ""

}  // namespace pkmdyn::gen
