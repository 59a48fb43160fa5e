// Output files that are whole or absent: nothing partial is left behind.
#pragma once

#include <string>

namespace pkmdyn::io {

// Writes text to path through a temporary file in the same directory and a
// rename. Throws input_error when the directory does not exist or the write fails.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace pkmdyn::io
