// libFuzzer target: the config expression parser (generator/expression.cpp),
// parse then evaluate as the loaders do. Any input must either give a finite
// double or be refused with expression_error; anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_common.hpp"
#include "pkmdyn/generator/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return -1;  // config fields are short
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Two constants, as a config's `constants:` would give (one exact, one irrational).
  static const pkmdyn::gen::constant_table constants = {
      {"d1", GiNaC::numeric(137, 1000)}, {"psi", GiNaC::Pi / 6}, {"w", GiNaC::sqrt(GiNaC::ex(2))}};
  try {
    const GiNaC::ex e = pkmdyn::gen::parse_expression(text, constants);
    const double v = pkmdyn::gen::to_double(e);
    if (!std::isfinite(v)) {
      std::fprintf(stderr, "to_double returned a non-finite value for \"%s\"\n", text.c_str());
      std::abort();
    }
  } catch (const pkmdyn::gen::expression_error&) {
  }
  return 0;
}
