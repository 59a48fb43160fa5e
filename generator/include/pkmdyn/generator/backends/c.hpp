// The C99 backend (generator/backends/c/): one header a mode with the
// prototypes and documentation, one .c a function holding its double (_d) and
// float (_f) variants, <math.h> only.
#pragma once

#include "pkmdyn/generator/backend.hpp"

namespace pkmdyn::gen {

const backend& c_backend();

}  // namespace pkmdyn::gen
