// The C++ printer: IR functions to plain C++17 (<cmath> only, templated on the
// scalar), in the file templates of generator/templates, with their counts.
#pragma once

#include <string>
#include <vector>

#include "pkmdyn/generator/models.hpp"

namespace pkmdyn::gen {

struct emit_options {
  std::string mechanism;  // namespace and file stem, e.g. "mepam"
  emission_mode mode = emission_mode::fixed;
  std::string structure;  // structure hash for the banner
  bool extern_c = false;  // C entry points (fixed mode)
};

// One statement per IR node: "const T t3 = t1 * q[2];". Inputs and constants
// print inline; guards print right after the node they test.
std::string print_body(const ir_function& f);
// A whole function template with its documentation comment.
std::string print_function(const ir_function& f);
std::string print_signature(const ir_function& f, const std::string& scalar, const std::string& name);

struct emitted_files {
  std::string header_name, header;
  std::string source_name, source;
};
emitted_files emit_files(const std::vector<model_function>& functions, const emit_options& o);

std::string print_constant(double v);

}  // namespace pkmdyn::gen
