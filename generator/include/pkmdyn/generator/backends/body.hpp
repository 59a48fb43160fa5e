// The statements of a generated function, shared by every backend: a dialect
// says how the language spells the scalar, a literal and a call.
#pragma once

#include <string>

#include "pkmdyn/generator/ir.hpp"

namespace pkmdyn::gen {

class dialect {
 public:
  virtual ~dialect() = default;
  virtual std::string scalar() const = 0;           // "T", "double", "float"
  virtual std::string literal(double v) const = 0;  // "T(0.5)", "0.5", "0.5f"
  virtual std::string call(const std::string& fn) const = 0;  // "sin" -> "sin" or "sinf"
  // What a guard compares with in this precision (ir_guard::threshold_in).
  virtual std::string threshold(const ir_guard& g) const = 0;
};

// "%.17g", always with a '.' or an exponent; refuses a non-finite value.
std::string print_constant(double v);
// v rounded to float, printed so it reads back exactly ("%.9g") with an 'f';
// refuses a value that overflows float.
std::string print_float_constant(double v);

// The non-finite input check that opens every function: one isfinite per
// input element, status_non_finite before anything is computed or written.
std::string print_finite_checks(const ir_function& f);

// One statement per IR node: "const T t3 = t1 * q[2];". Inputs and constants
// print inline; guards print right after the node they test.
std::string print_body(const ir_function& f, const dialect& d);

// The parameter list "const T* q, ..., T* lambda": inputs, then outputs.
std::string print_parameters(const ir_function& f, const std::string& scalar);

// The function's documentation: what it does, its arrays, its counts.
std::string print_doc(const ir_function& f);

}  // namespace pkmdyn::gen
