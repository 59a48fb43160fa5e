// Shared by the libFuzzer targets: what an accepted refusal looks like.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace pkmdyn_fuzz {

// Inputs above this size only slow the fuzzer down; the loaders read small files.
constexpr std::size_t max_input = 64 * 1024;

// A loader refusal must be "<source>:<line>: ..." (interfaces.md, errors.hpp).
inline void check_located(const char* what, const std::string& source) {
  const std::string msg = what;
  bool ok = msg.compare(0, source.size() + 1, source + ":") == 0;
  std::size_t i = source.size() + 1;
  std::size_t digits = 0;
  while (ok && i < msg.size() && msg[i] >= '0' && msg[i] <= '9') ++i, ++digits;
  ok = ok && digits > 0 && msg.compare(i, 2, ": ") == 0;
  if (!ok) {
    std::fprintf(stderr, "refusal without \"%s:<line>: \": %s\n", source.c_str(), what);
    std::abort();
  }
}

}  // namespace pkmdyn_fuzz
