#include "pkmdyn/generator/backends/text.hpp"

#include <cctype>

namespace pkmdyn::gen {

std::string substitute(std::string text, const std::vector<std::pair<std::string, std::string>>& values) {
  for (const auto& [key, value] : values) {
    const std::string mark = "{{" + key + "}}";
    for (std::size_t pos = text.find(mark); pos != std::string::npos; pos = text.find(mark, pos + value.size()))
      text.replace(pos, mark.size(), value);
  }
  return text;
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

const char* mode_doc(emission_mode m) {
  switch (m) {
    case emission_mode::fixed: return "Geometry and inertial parameters folded in as constants.";
    case emission_mode::inertia: return "Geometry folded in; inertial parameters are the input chi (or chi_base).";
    case emission_mode::geometry:
      return "Lengths, vertex coordinates and inertial parameters are inputs; joint types and angles are fixed.";
  }
  return "";
}

}  // namespace pkmdyn::gen
