// api::evaluator: the checks and errors the interpreter and compiled code share.
#include "pkmdyn/api/evaluator.hpp"

#include <cmath>
#include <utility>

#include "pkmdyn/status.hpp"

namespace pkmdyn::api {

evaluator::evaluator(gen::function_spec spec, std::string name, std::vector<argument> inputs,
                     std::vector<argument> outputs)
    : spec_(spec), name_(std::move(name)), inputs_(std::move(inputs)), outputs_(std::move(outputs)) {}

int evaluator::evaluate(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const {
  if (in.size() != inputs_.size())
    throw input_error(name() + ": " + std::to_string(in.size()) + " inputs given, it takes " +
                      std::to_string(inputs_.size()));
  for (std::size_t k = 0; k < in.size(); ++k)
    if (in[k].size() != inputs_[k].size)
      throw input_error(name() + ": input " + inputs_[k].name + ": " + std::to_string(in[k].size()) +
                        " values, it takes " + std::to_string(inputs_[k].size));
  return run(in, out);
}

void evaluator::evaluate_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                              int* status) const {
  if (in.size() != inputs_.size() || out.size() != outputs_.size())
    throw input_error(name() + ": " + std::to_string(in.size()) + " input and " + std::to_string(out.size()) +
                      " output arrays given, it takes " + std::to_string(inputs_.size()) + " and " +
                      std::to_string(outputs_.size()));
  run_rows(n, in, out, status);
}

kinematics_error evaluator::failure(int status, const std::vector<std::vector<double>>& in,
                                    const std::string& where) const {
  std::string what = where + name() + ": " + status_message(status);
  if (status == model_non_finite_input)
    for (std::size_t k = 0; k < in.size() && k < inputs_.size(); ++k)
      for (std::size_t i = 0; i < in[k].size(); ++i)
        if (!std::isfinite(in[k][i]))
          return kinematics_error(failure_of(status), -1,
                                  what + " (" + inputs_[k].name + "[" + std::to_string(i) + "] = " +
                                      std::to_string(in[k][i]) + ")");
  return kinematics_error(failure_of(status), -1, what);
}

std::size_t evaluator::input_index(const std::string& n) const {
  for (std::size_t k = 0; k < inputs_.size(); ++k)
    if (inputs_[k].name == n) return k;
  throw input_error(name() + " has no input '" + n + "'");
}

std::size_t evaluator::output_index(const std::string& n) const {
  for (std::size_t k = 0; k < outputs_.size(); ++k)
    if (outputs_[k].name == n) return k;
  throw input_error(name() + " has no output '" + n + "'");
}

}  // namespace pkmdyn::api
