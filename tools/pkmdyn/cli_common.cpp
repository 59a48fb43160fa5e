#include "cli_common.hpp"

#include <filesystem>
#include <iostream>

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

}  // namespace pkmdyn::cli
