#include "pkmdyn/io/files.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "pkmdyn/errors.hpp"

namespace pkmdyn::io {

namespace fs = std::filesystem;

void write_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw input_error(path + ": directory " + dir.string() + " does not exist");
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw input_error(path + ": cannot write");
    }
  }
  fs::rename(tmp, target);
}

}  // namespace pkmdyn::io
