// What evaluates a generated function: the interpreter of its derived program
// (api::model) or its compiled code (api::compiled_function). Both have the same
// named arguments, the same checks and errors, and the same evaluate and
// evaluate_rows, so a caller (torques, identification, Python) takes either.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/function_spec.hpp"

namespace pkmdyn::api {

// A named input or output array of a function: `size` doubles, `doc` its frame and unit.
struct argument {
  std::string name;
  std::size_t size = 0;
  std::string doc;
};

class evaluator {
 public:
  virtual ~evaluator() = default;

  const gen::function_spec& spec() const { return spec_; }
  // The generated function's name, e.g. "regressor_base".
  const std::string& name() const { return name_; }
  // In the order of the generated function's parameters (inputs, then outputs).
  const std::vector<argument>& inputs() const { return inputs_; }
  const std::vector<argument>& outputs() const { return outputs_; }

  // One state: in[k] holds inputs()[k].size values; out is resized to the
  // outputs. Returns the status (0 ok, model_status otherwise; outputs
  // unspecified then). input_error when the counts or sizes of `in` are wrong.
  int evaluate(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const;
  // n states: in[k] points to n x inputs()[k].size values row-major; out[k] to
  // n x outputs()[k].size, status to n ints. Each row is one call of evaluate
  // (a row whose status is nonzero has unspecified outputs). input_error when
  // the numbers of arrays are wrong.
  void evaluate_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                     int* status) const;
  // The error for a nonzero status of evaluate(in, ...): "<where><name>: <status
  // message>", naming the first non-finite element of `in` for status -6.
  kinematics_error failure(int status, const std::vector<std::vector<double>>& in, const std::string& where = "") const;
  // Index of the input or output called `name`; input_error when there is none.
  std::size_t input_index(const std::string& name) const;
  std::size_t output_index(const std::string& name) const;

 protected:
  evaluator(gen::function_spec spec, std::string name, std::vector<argument> inputs, std::vector<argument> outputs);
  evaluator(const evaluator&) = default;
  evaluator(evaluator&&) = default;
  evaluator& operator=(const evaluator&) = default;
  evaluator& operator=(evaluator&&) = default;

 private:
  // Called with the numbers and sizes of the arrays checked.
  virtual int run(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const = 0;
  virtual void run_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                        int* status) const = 0;

  gen::function_spec spec_;
  std::string name_;
  std::vector<argument> inputs_, outputs_;
};

}  // namespace pkmdyn::api
