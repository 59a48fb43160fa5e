// libFuzzer target: the trajectory loader (generator/trajectory_loader.cpp).
// Any input must either load or be refused with pkmdyn::input_error naming
// "<file>:<line>:"; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/trajectory_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > pkmdyn_fuzz::max_input) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz_trajectory.yaml";
  try {
    (void)pkmdyn::gen::parse_trajectory(text, source);
  } catch (const pkmdyn::input_error& e) {
    pkmdyn_fuzz::check_located(e.what(), source);
  }
  return 0;
}
