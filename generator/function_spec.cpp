#include "pkmdyn/generator/function_spec.hpp"

#include "pkmdyn/errors.hpp"

namespace pkmdyn::gen {

const char* method_name(function_method m) {
  return m == function_method::ki ? "ki" : m == function_method::noc ? "noc" : "";
}

const char* params_name(parameter_set p) {
  return p == parameter_set::full ? "full" : p == parameter_set::base ? "base" : "";
}

std::string function_spec::name() const {
  const std::string mp = std::string(method_name(method)) + "_" + params_name(params);
  switch (scope) {
    case function_scope::igm: return "igm";
    case function_scope::kinematics: return "kinematics";
    case function_scope::jm_lu: return "jm_lu";
    case function_scope::idm: return "idm_" + mp;
    case function_scope::idm_dense: return "idm_" + mp + "_dense";
    case function_scope::idm_lu: return "idm_" + mp + "_lu";
    case function_scope::inertia: return "inertia_" + mp;
    case function_scope::regressor: return std::string("regressor_") + params_name(params);
    case function_scope::pipeline: return "pipeline_" + mp;
    case function_scope::ddm: return "ddm_" + mp;
  }
  return "";
}

std::vector<function_spec> function_spec::all(emission_mode mode) {
  using fs = function_scope;
  using fm = function_method;
  using ps = parameter_set;
  std::vector<function_spec> r = {{fs::igm, fm::none, ps::none, mode},
                                  {fs::kinematics, fm::none, ps::none, mode},
                                  {fs::jm_lu, fm::none, ps::none, mode}};
  for (ps p : {ps::full, ps::base}) {
    // The regressor is the Khalil-Ibrahim model at unit parameters.
    r.push_back({fs::regressor, fm::ki, p, mode});
    for (fm m : {fm::ki, fm::noc})
      for (fs s : {fs::idm, fs::inertia, fs::pipeline, fs::ddm}) r.push_back({s, m, p, mode});
    r.push_back({fs::idm_dense, fm::noc, p, mode});
    r.push_back({fs::idm_lu, fm::ki, p, mode});
  }
  return r;
}

function_spec function_spec::from_name(const std::string& name, emission_mode mode) {
  std::string known;
  for (const function_spec& s : all(mode)) {
    if (s.name() == name) return s;
    known += (known.empty() ? "" : ", ") + s.name();
  }
  throw input_error("unknown function '" + name + "'; the functions are " + known);
}

}  // namespace pkmdyn::gen
