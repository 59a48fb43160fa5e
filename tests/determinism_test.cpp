// Generation is deterministic in process: two generations in one process give
// byte-identical files, equal to the checked-in generated/ (what the CLI
// writes; generated_golden checks that), with nothing re-executed and
// whatever the address-space layout (GiNaC seeds its hashes with addresses).
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "pkmdyn/api.hpp"

using namespace pkmdyn;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first line where a and b differ, for the message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(x, la)), gb = static_cast<bool>(std::getline(y, lb));
    if (!ga && !gb) return "equal";
    if (la != lb || ga != gb) return "line " + std::to_string(line) + ":\n  " + la + "\n  " + lb;
  }
}

gen::generation generate_mepam() {
  return api::generate(api::mechanism::load(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml"));
}

}  // namespace

TEST_CASE("two generations in one process write the same files as the checked-in generated/", "[determinism]") {
  const gen::generation first = generate_mepam();
  const gen::generation second = generate_mepam();
  REQUIRE(first.files.size() == second.files.size());
  for (const auto& [name, text] : first.files) {
    INFO(name);
    const auto it = second.files.find(name);
    REQUIRE(it != second.files.end());
    INFO("second generation differs at " << first_difference(text, it->second));
    CHECK(text == it->second);
    const std::string golden = slurp(std::string(PKMDYN_SOURCE_DIR) + "/generated/mepam/" + name);
    INFO("generated/ differs at " << first_difference(text, golden));
    CHECK(text == golden);
  }
}
