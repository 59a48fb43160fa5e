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

// Found by tests/fuzz (fuzz_expression; inputs in tests/fuzz/regressions/fuzz_expression).
TEST_CASE("fuzz regressions: powers too large to evaluate are refused at once", "[expression][fuzz]") {
  using Catch::Contains;
  // GiNaC evaluated these exactly: minutes and gigabytes before any refusal.
  CHECK_THAT(refusal("077775333770577^05555755"), Contains("'^' at column 16") && Contains("too large to evaluate"));
  CHECK_THAT(refusal("2^(10^400)"), Contains("too large to evaluate"));
  CHECK_THAT(refusal("sqrt(2)^1000000"), Contains("too large to evaluate"));
  CHECK_THAT(refusal("(2^(1/3)*3^(1/5))^1000000000"), Contains("too large to evaluate"));
  // A symbolic exponent is bounded by its value (CLN gave 1 for this one).
  CHECK_THAT(refusal("2^(pi*10^300)"), Contains("too large to evaluate"));
  // Large but representable powers still evaluate, and 10^400 is still out of the double range.
  CHECK(to_double(parse("2^1000")) == std::ldexp(1.0, 1000));
  CHECK(to_double(parse("(1+sqrt(2))^10")) == Approx(std::pow(1 + std::sqrt(2.0), 10)));
  CHECK(to_double(parse("(-1)^(10^300)")) == 1.0);
  CHECK_THAT(refusal("10^400"), Contains("out of the range"));
}

TEST_CASE("fuzz regressions: zero to a symbolic non-positive power", "[expression][fuzz]") {
  using Catch::Contains;
  // GiNaC threw from evalf and leaked; now refused while parsing.
  CHECK_THAT(refusal("-(2+--(1+1^cos(w))^w+1^1+0^-w)", {{"w", GiNaC::sqrt(GiNaC::ex(2))}}),
             Contains("zero raised to a non-positive power at column 27"));
  CHECK_THAT(refusal("0^-sqrt(2)"), Contains("zero raised to a non-positive power at column 2"));
  CHECK_THAT(refusal("0^sin(0)"), Contains("zero raised to a non-positive power"));
  CHECK(to_double(parse("0^pi")) == 0.0);
  // 0^pi stayed unevaluated, so dividing by it passed the division check and GiNaC threw (and leaked).
  CHECK_THAT(refusal("pi/0^psi", {{"psi", GiNaC::Pi / 6}}), Contains("division by zero at column 3"));
  CHECK_THAT(refusal("1/(sqrt(2)^2-2)"), Contains("division by zero at column 2"));
}

TEST_CASE("fuzz regressions: expression size with named constants", "[expression][fuzz]") {
  using Catch::Contains;
  constant_table c{{"c0", GiNaC::sqrt(GiNaC::ex(2))}};
  std::string msg;
  for (int k = 1; k < 40 && msg.empty(); ++k) {
    const std::string prev = "c" + std::to_string(k - 1);
    const std::string text = prev + " + sin(" + prev + ")";
    msg = refusal(text, c);
    if (msg.empty()) c["c" + std::to_string(k)] = parse(text, c);
  }
  CHECK_THAT(msg, Contains("\"c7 + sin(c7)\": too large") && Contains("more than 1000 terms"));
  CHECK(pkmdyn::gen::expression_size(c["c7"], 100000) <= pkmdyn::gen::max_expression_nodes);
}
