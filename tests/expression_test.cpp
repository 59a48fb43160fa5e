// The config expression grammar: what it accepts, with exact values, and what
// it refuses, with a message naming the offending token.
#include "pkmdyn/generator/expression.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using pkmdyn::gen::constant_table;
using pkmdyn::gen::expression_error;
using pkmdyn::gen::parse_expression;
using pkmdyn::gen::to_double;

namespace {

GiNaC::ex parse(const std::string& s, const constant_table& c = {}) { return parse_expression(s, c); }

bool same(const GiNaC::ex& a, const GiNaC::ex& b) { return (a - b).expand().is_zero(); }

// The refusal message of `text`, or "" when it was accepted.
std::string refusal(const std::string& text, const constant_table& c = {}) {
  try {
    to_double(parse_expression(text, c));
  } catch (const expression_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("decimal literals become exact rationals", "[expression]") {
  CHECK(same(parse("1"), GiNaC::numeric(1)));
  CHECK(same(parse("0.137"), GiNaC::numeric(137, 1000)));
  CHECK(same(parse("1e-6"), GiNaC::numeric(1, 1000000)));
  CHECK(same(parse(".5"), GiNaC::numeric(1, 2)));
  CHECK(same(parse("2.5E3"), GiNaC::numeric(2500)));
  CHECK(same(parse("1.5e+2"), GiNaC::numeric(150)));
  CHECK(same(parse("007.50"), GiNaC::numeric(15, 2)));
  CHECK(same(parse("2.851e-6"), GiNaC::numeric(2851, 1000000000)));
  CHECK(GiNaC::is_a<GiNaC::numeric>(parse("0.1")));
  // Correctly rounded conversion: the same double as the C++ literal.
  CHECK(to_double(parse("0.1")) == 0.1);
  CHECK(to_double(parse("0.137")) == 0.137);
  CHECK(to_double(parse("1.5707963267948966")) == 1.5707963267948966);
  CHECK(to_double(parse("1e-6")) == 1e-6);
}

TEST_CASE("operators, precedence and functions", "[expression]") {
  CHECK(same(parse("pi/2"), GiNaC::Pi / 2));
  CHECK(same(parse("7*pi/6"), GiNaC::numeric(7, 6) * GiNaC::Pi));
  CHECK(same(parse("-2^2"), GiNaC::numeric(-4)));
  CHECK(same(parse("(-2)^2"), GiNaC::numeric(4)));
  CHECK(same(parse("(2^3)^2"), GiNaC::numeric(64)));
  CHECK(same(parse("2^(3^2)"), GiNaC::numeric(512)));
  CHECK(same(parse("2^-1"), GiNaC::numeric(1, 2)));
  CHECK(same(parse("2*-3"), GiNaC::numeric(-6)));
  CHECK(same(parse("1-2-3"), GiNaC::numeric(-4)));
  CHECK(same(parse("8/2/2"), GiNaC::numeric(2)));
  CHECK(same(parse("2+3*4"), GiNaC::numeric(14)));
  CHECK(same(parse("-(1+2)"), GiNaC::numeric(-3)));
  CHECK(same(parse("--1"), GiNaC::numeric(1)));
  CHECK(same(parse("+1"), GiNaC::numeric(1)));
  CHECK(same(parse("  1 +\t2 "), GiNaC::numeric(3)));
  CHECK(same(parse("sqrt(4)"), GiNaC::numeric(2)));
  CHECK(same(parse("sin(pi/6)"), GiNaC::numeric(1, 2)));
  CHECK(same(parse("cos(0)"), GiNaC::numeric(1)));
  CHECK(same(parse("tan(pi/4)"), GiNaC::numeric(1)));
  CHECK(same(parse("cos(pi/6)"), GiNaC::sqrt(GiNaC::ex(3)) / 2));
  CHECK(to_double(parse("2^0.5")) == Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(to_double(parse("sin(1)")) == Approx(std::sin(1.0)).epsilon(1e-15));
  CHECK(to_double(parse("-0.052*sin(pi/6)")) == -0.026);
}

TEST_CASE("named constants", "[expression]") {
  constant_table c{{"wz", GiNaC::numeric(11, 100)}, {"d_3", GiNaC::numeric(52, 1000)}};
  CHECK(same(parse("2*wz", c), GiNaC::numeric(22, 100)));
  CHECK(same(parse("d_3*cos(pi/3)", c), GiNaC::numeric(26, 1000)));
  CHECK_THAT(refusal("wz2", c), Catch::Contains("unknown name 'wz2'") && Catch::Contains("wz"));
}

TEST_CASE("refused expressions name the offending token", "[expression]") {
  using Catch::Contains;
  CHECK_THAT(refusal("2^3^2"), Contains("parentheses") && Contains("a^b^c"));
  CHECK_THAT(refusal("2^-3^2"), Contains("parentheses"));
  CHECK_THAT(refusal("exp(1)"), Contains("'exp'") && Contains("not allowed"));
  CHECK_THAT(refusal("log(2)"), Contains("'log'"));
  CHECK_THAT(refusal("atan2(1, 2)"), Contains("'atan2'"));
  CHECK_THAT(refusal("atan2"), Contains("'atan2'"));
  CHECK_THAT(refusal("foo"), Contains("unknown name 'foo'"));
  CHECK_THAT(refusal("2*bar+1"), Contains("'bar'") && Contains("column 3"));
  CHECK_THAT(refusal(""), Contains("empty"));
  CHECK_THAT(refusal("   "), Contains("empty"));
  CHECK_THAT(refusal("1 2"), Contains("'2'") && Contains("column 3"));
  CHECK_THAT(refusal("pi/2)"), Contains("')'"));
  CHECK_THAT(refusal("2 pi"), Contains("'pi'"));
  CHECK_THAT(refusal("1+"), Contains("end of expression"));
  CHECK_THAT(refusal("(1"), Contains("')'"));
  CHECK_THAT(refusal("sin 1"), Contains("'sin'") && Contains("'('"));
  CHECK_THAT(refusal("sin(1, 2)"), Contains("','"));
  CHECK_THAT(refusal("1e"), Contains("'1e'"));
  CHECK_THAT(refusal("1.2.3"), Contains("'.3'"));
  CHECK_THAT(refusal("3 # comment"), Contains("'#'"));
  CHECK_THAT(refusal("1/0"), Contains("division by zero"));
  CHECK_THAT(refusal("0^-1"), Contains("zero"));
  CHECK_THAT(refusal("tan(pi/2)"), Contains("tan(pi/2)"));
  CHECK_THAT(refusal("1e999"), Contains("out of range"));
  CHECK_THAT(refusal("10^400"), Contains("out of the range"));
  CHECK_THAT(refusal("sqrt(-1)"), Contains("not a real number"));
  CHECK_THAT(refusal("true"), Contains("'true'"));
  CHECK_THAT(refusal(".inf"), Contains("'.'"));
  CHECK_THAT(refusal("0x10"), Contains("'x10'"));
  // Every message quotes the whole expression.
  CHECK_THAT(refusal("exp(1)"), Contains("\"exp(1)\""));
}

TEST_CASE("identifier and reserved-name helpers", "[expression]") {
  CHECK(pkmdyn::gen::is_identifier("d_3"));
  CHECK(pkmdyn::gen::is_identifier("_x1"));
  CHECK_FALSE(pkmdyn::gen::is_identifier("3d"));
  CHECK_FALSE(pkmdyn::gen::is_identifier(""));
  CHECK_FALSE(pkmdyn::gen::is_identifier("a-b"));
  CHECK(pkmdyn::gen::is_reserved_name("pi"));
  CHECK(pkmdyn::gen::is_reserved_name("sqrt"));
  CHECK_FALSE(pkmdyn::gen::is_reserved_name("wz"));
}
