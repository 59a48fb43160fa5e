#include "cli_common.hpp"

#include <filesystem>
#include <iostream>

#include "pkmdyn/generator/reference_pose.hpp"

namespace pkmdyn::cli {

std::string default_config() {
  if (std::filesystem::exists(PKMDYN_SOURCE_CONFIG)) return PKMDYN_SOURCE_CONFIG;
  return PKMDYN_INSTALLED_CONFIG;
}

api::mechanism load_config(const std::string& path) {
  return api::mechanism::load(path.empty() ? default_config() : path);
}

void emit(const std::string& csv, const std::string& out) {
  if (out.empty())
    std::cout << csv;
  else
    write_atomically(out, csv);
}

std::string with_thresholds_pose(const std::string& text, const api::mechanism& m, bool json) {
  const gen::reference_values& ref = m.reference();
  if (json) {
    const std::size_t close = text.rfind('}');
    if (close == std::string::npos) return text;
    std::string value = "null";
    if (ref.pose) {
      const auto& x = *ref.pose;
      value = std::string("{\"source\": \"") + (ref.pose_automatic ? "automatic" : "home") + "\", \"p\": [" +
              number_text(x[0]) + ", " + number_text(x[1]) + ", " + number_text(x[2]) + "], \"phi\": [" +
              number_text(x[3]) + ", " + number_text(x[4]) + ", " + number_text(x[5]) + "]}";
    }
    return text.substr(0, close) + ", \"thresholds_pose\": " + value + text.substr(close);
  }
  const std::string line = ref.pose ? gen::describe_reference_pose(*ref.pose, ref.pose_automatic)
                                    : "none (a leg has no closed-form inverse geometry): the thresholds are 0";
  return text + "\nThresholds of the singularity guards (statuses -2, -3, -5) from " + line + ".\n";
}

}  // namespace pkmdyn::cli
