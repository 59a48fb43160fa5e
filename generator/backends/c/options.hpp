// Options of the C99 backend that are not the IR's: names, precisions, layout.
#pragma once

#include <string>

namespace pkmdyn::gen::c {

// Every file goes under "c/" of the output directory: one header a mode
// ("c/mepam_fixed.h") and one source a function ("c/mepam_fixed_igm.c").
inline constexpr const char* folder = "c/";

struct precision {
  const char* scalar;  // "double", "float"
  const char* suffix;  // of every function name: "_d", "_f"
};
inline constexpr precision precisions[] = {{"double", "_d"}, {"float", "_f"}};

// A function's C name without the precision suffix: "mepam_fixed_igm".
inline std::string function_stem(const std::string& mode_stem, const std::string& function) {
  return mode_stem + "_" + function;
}

}  // namespace pkmdyn::gen::c
