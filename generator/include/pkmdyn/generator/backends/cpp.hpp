// The C++ backend (generator/backends/cpp/): C++17 templates on the scalar,
// <cmath> only, one function a header and a source (explicit double and float
// instantiations, declared extern in the header), an umbrella header a mode,
// and in fixed mode extern "C" entry points with their C header.
#pragma once

#include <string>

#include "pkmdyn/generator/backend.hpp"
#include "pkmdyn/generator/backends/body.hpp"

namespace pkmdyn::gen {

// The statements of f in the C++ dialect (T(0.5), sqrt, abs).
std::string print_body(const ir_function& f);
// The whole function template with its documentation comment.
std::string print_function(const ir_function& f);

const backend& cpp_backend();

}  // namespace pkmdyn::gen
