// Options of the C++ backend that are not the IR's: names and file layout.
#pragma once

#include <string>

namespace pkmdyn::gen::cpp {

// Umbrella header of a mode, e.g. "mepam_fixed.hpp"; its functions go to
// "<mode>/<function>.hpp" and ".cpp" beside it.
inline std::string umbrella_name(const std::string& stem) { return stem + ".hpp"; }
// The C header of the extern "C" entry points (fixed mode), e.g. "mepam_fixed_capi.h".
inline std::string capi_name(const std::string& stem) { return stem + "_capi.h"; }
// The C entry point of a function: double, and float with the suffix "_f".
inline std::string c_entry(const std::string& mechanism, const std::string& function) {
  return "pkmdyn_" + mechanism + "_" + function;
}
inline constexpr const char* float_suffix = "_f";

}  // namespace pkmdyn::gen::cpp
