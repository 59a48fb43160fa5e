// Running the pkmdyn binary from a test: a scratch directory, the command's
// exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pkmdyn::test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A fresh scratch directory, removed at the end of the test case.
struct scratch_dir {
  fs::path path;
  explicit scratch_dir(const std::string& tag) {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("pkmdyn_" + tag + "." + std::to_string(::getpid()) + "." + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
  // Files in it other than the given ones (what a failed command left behind).
  int entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(path)) ++n;
    return n;
  }
};

struct cli_result {
  int code = -1;
  std::string out, err;
};

// Runs build/bin/pkmdyn with `args` (shell syntax) from directory `cwd`;
// stdout and stderr go to files beside `scratch`, not into it. A command the
// shell reports killed by a signal (exit status above 128) gets code -1.
inline cli_result run_pkmdyn_from(const std::string& args, const fs::path& scratch, const fs::path& cwd) {
  const fs::path out = scratch.parent_path() / (scratch.filename().string() + ".stdout");
  const fs::path err = scratch.parent_path() / (scratch.filename().string() + ".stderr");
  const std::string cmd = "cd '" + cwd.string() + "' && '" + std::string(PKMDYN_BINARY_DIR) + "/bin/pkmdyn' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  cli_result r;
  r.code = WIFEXITED(status) && WEXITSTATUS(status) <= 128 ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(err, ec);
  return r;
}

// The same from the source tree.
inline cli_result run_pkmdyn(const std::string& args, const fs::path& scratch) {
  return run_pkmdyn_from(args, scratch, PKMDYN_SOURCE_DIR);
}

}  // namespace pkmdyn::test
