// Any config name is accepted; the generated code uses a C++ identifier made
// from it (generator/mechanism.cpp, cpp_identifier), and only a name with no
// letter or digit is refused.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "pkmdyn/errors.hpp"
#include "pkmdyn/generator/generate.hpp"
#include "pkmdyn/generator/mechanism.hpp"

using namespace pkmdyn;

namespace {

std::string mepam_text_named(const std::string& name) {
  std::ifstream in(std::string(PKMDYN_SOURCE_DIR) + "/configs/mepam.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::size_t at = text.find("name: mepam");
  REQUIRE(at != std::string::npos);
  return text.replace(at, 11, "name: " + name);
}

}  // namespace

TEST_CASE("the identifier made from a name", "[identifier]") {
  CHECK(gen::cpp_identifier("mepam") == "mepam");
  CHECK(gen::cpp_identifier("my-robot") == "my_robot");
  CHECK(gen::cpp_identifier("Gough--Stewart (6-6)") == "gough_stewart_6_6");
  CHECK(gen::cpp_identifier("2dof") == "m_2dof");
  CHECK(gen::cpp_identifier("int") == "int_m");
  CHECK(gen::cpp_identifier("__x__") == "x");
  CHECK(gen::cpp_identifier("---").empty());
}

TEST_CASE("a config named like a user names it loads, and the report says the identifier", "[identifier]") {
  const mechanism_description m = gen::parse_mechanism(mepam_text_named("\"my robot, v2\""), "my.yaml");
  CHECK(m.name == "my robot, v2");
  CHECK(gen::mechanism_identifier(m) == "my_robot_v2");
  CHECK(gen::report_markdown(m, {}).find("`my_robot_v2` (a C++ identifier made from `my robot, v2`)") !=
        std::string::npos);
}

TEST_CASE("a name with no letter or digit is refused, naming file, line and key", "[identifier]") {
  try {
    gen::parse_mechanism(mepam_text_named("\"--\""), "dashes.yaml");
    FAIL("accepted");
  } catch (const input_error& e) {
    const std::string what = e.what();
    CHECK(what.rfind("dashes.yaml:", 0) == 0);
    CHECK(what.find(": name: '--' has no letter or digit to make the C++ identifier of the generated code from") !=
          std::string::npos);
  }
}
