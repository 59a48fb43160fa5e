// Text helpers the backends share: file templates and names.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pkmdyn/generator/kk.hpp"

namespace pkmdyn::gen {

// Replaces every {{key}} of `text` by its value, keys in the order given.
std::string substitute(std::string text, const std::vector<std::pair<std::string, std::string>>& values);
std::string upper(std::string s);
// One sentence on what a mode folds in and what it takes as input.
const char* mode_doc(emission_mode m);

}  // namespace pkmdyn::gen
