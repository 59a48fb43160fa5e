// A code backend turns the IR functions of one mode into the files of one
// language (generator/backends/<language>/: printer, templates, options).
// generate() runs every backend of backends() on every mode; the steps to add
// one are in generator/backends/README.md.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pkmdyn/generator/models.hpp"

namespace pkmdyn::gen {

struct emit_options {
  std::string mechanism;  // identifier: namespace and file stem, e.g. "mepam"
  emission_mode mode = emission_mode::fixed;
  std::string structure;  // structure hash for the banner
  bool extern_c = false;  // C entry points of the C++ backend (fixed mode)
};

// Relative path in the output directory -> file text.
using file_map = std::map<std::string, std::string>;

class backend {
 public:
  virtual ~backend() = default;
  virtual const char* name() const = 0;
  // Adds the files of `functions` (all of one mode) to `files`.
  virtual void emit(const std::vector<model_function>& functions, const emit_options& o, file_map& files) const = 0;
};

// Every backend, in the order their files are written.
const std::vector<const backend*>& backends();

}  // namespace pkmdyn::gen
