// The C++ printer and the lowering beneath it, one IR node kind at a time, on
// tiny straight-line programs: the printed statement, its count (interfaces.md
// section 4 counting rules), folding, guards, CSE, dead code, what is refused,
// and determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pkmdyn/generator/backends/cpp.hpp"
#include "pkmdyn/generator/ir.hpp"
#include "pkmdyn/generator/mechanism.hpp"
#include "pkmdyn/generator/models.hpp"
#include "pkmdyn/generator/slp.hpp"

using namespace pkmdyn;
using GiNaC::ex;

namespace {

// Lowers the one-output program y = {values} over input x[n].
struct tiny {
  gen::program p;
  std::vector<ex> x;
  explicit tiny(std::size_t n = 3) : x(p.input("x", n, "test input")) {}
  gen::ir_function lower(const std::vector<ex>& values) {
    p.output("y", values, "test output");
    return gen::lower(p, "f", "a test function");
  }
};

gen::op_counts counts(long mul, long div, long add, std::map<std::string, long> calls = {}) {
  gen::op_counts c;
  c.mul = mul;
  c.div = div;
  c.add = add;
  c.calls = std::move(calls);
  return c;
}

std::string str(const gen::op_counts& c) {
  std::string s = "mul " + std::to_string(c.mul) + ", div " + std::to_string(c.div) + ", add " + std::to_string(c.add);
  for (const auto& [fn, n] : c.calls) s += ", " + fn + " " + std::to_string(n);
  return s;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

// The only node of `f` that is not an input or a constant.
gen::op_kind single_operation(const gen::ir_function& f) {
  int found = -1;
  for (std::size_t k = 0; k < f.nodes.size(); ++k) {
    const auto op = f.nodes[k].op;
    if (op == gen::op_kind::input || op == gen::op_kind::constant) continue;
    if (found >= 0) throw std::runtime_error("more than one operation");
    found = static_cast<int>(k);
  }
  if (found < 0) throw std::runtime_error("no operation");
  return f.nodes[found].op;
}

void check_one(const gen::ir_function& f, gen::op_kind kind, const std::string& body, const gen::op_counts& c) {
  INFO("printed:\n" << gen::print_body(f));
  CHECK(single_operation(f) == kind);
  CHECK(gen::print_body(f) == body);
  INFO("counts " << str(f.counts()) << ", expected " << str(c));
  CHECK(f.counts() == c);
}

}  // namespace

// --- one test per node kind ---------------------------------------------------------

TEST_CASE("printer: input") {
  tiny t;
  const auto f = t.lower({t.x[2]});
  REQUIRE(f.nodes.size() == 1);
  CHECK(f.nodes[0].op == gen::op_kind::input);
  CHECK(f.nodes[0].array == 0);
  CHECK(f.nodes[0].slot == 2);
  CHECK(gen::print_body(f) == "  y[0] = x[2];\n");
  CHECK(f.counts() == counts(0, 0, 0));
}

TEST_CASE("printer: constant") {
  tiny t;
  const auto f = t.lower({gen::number(0.5), gen::number(3)});
  REQUIRE(f.nodes.size() == 2);
  CHECK(f.nodes[0].op == gen::op_kind::constant);
  CHECK(gen::print_body(f) == "  y[0] = T(0.5);\n  y[1] = T(3.0);\n");
  CHECK(f.counts() == counts(0, 0, 0));
}

TEST_CASE("printer: add") {
  tiny t;
  check_one(t.lower({t.x[1] + t.x[0]}), gen::op_kind::add, "  const T t0 = x[0] + x[1];\n  y[0] = t0;\n",
            counts(0, 0, 1));
}

TEST_CASE("printer: sub") {
  tiny t;
  check_one(t.lower({t.x[0] - t.x[1]}), gen::op_kind::sub, "  const T t0 = x[0] - x[1];\n  y[0] = t0;\n",
            counts(0, 0, 1));
}

TEST_CASE("printer: neg (a standalone negation counts one add)") {
  SECTION("a negated operand of a call") {
    tiny t;
    // sqrt(-x0): the sign cannot fold into sqrt, so it is materialised.
    const auto f = t.lower({GiNaC::sqrt(-t.x[0])});
    INFO(gen::print_body(f));
    CHECK(gen::print_body(f) == "  const T t0 = -x[0];\n  const T t1 = sqrt(t0);\n  y[0] = t1;\n");
    CHECK(f.counts() == counts(0, 0, 1, {{"sqrt", 1}}));
  }
  SECTION("a signed guard of a negated value") {
    tiny t;
    t.p.guard(-t.x[0], true, 0.0, gen::status_out_of_range, "x0 must not be positive", false);
    const auto f = t.lower({t.x[1]});
    check_one(f, gen::op_kind::neg,
              "  const T t0 = -x[0];\n  if (!(t0 >= T(0.0))) return -4;  // x0 must not be positive\n  y[0] = x[1];\n",
              counts(0, 0, 1));
  }
  SECTION("a negated output is printed as -t and counted") {
    tiny t;
    const auto f = t.lower({-(t.x[0] * t.x[1])});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] * x[1];\n  y[0] = -t0;\n");
    CHECK(f.counts() == counts(1, 0, 1));
  }
  SECTION("a negated constant output is a constant, not counted") {
    tiny t;
    const auto f = t.lower({gen::number(-0.25)});
    CHECK(gen::print_body(f) == "  y[0] = -T(0.25);\n");
    CHECK(f.counts() == counts(0, 0, 0));
  }
}

TEST_CASE("printer: mul") {
  tiny t;
  check_one(t.lower({t.x[1] * t.x[0]}), gen::op_kind::mul, "  const T t0 = x[0] * x[1];\n  y[0] = t0;\n",
            counts(1, 0, 0));
  SECTION("x^2 is x*x, x^3 two multiplications") {
    tiny u;
    const auto f = u.lower({GiNaC::pow(u.x[0], 2)});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] * x[0];\n  y[0] = t0;\n");
    CHECK(f.counts() == counts(1, 0, 0));
    tiny v;
    const auto g = v.lower({GiNaC::pow(v.x[0], 3)});
    CHECK(g.counts() == counts(2, 0, 0));
  }
  SECTION("multiplication by a constant, by 1 and by -1") {
    tiny u;
    const auto f = u.lower({3 * u.x[0], 1 * u.x[1], -1 * u.x[2]});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] * T(3.0);\n  y[0] = t0;\n  y[1] = x[1];\n  y[2] = -x[2];\n");
    CHECK(f.counts() == counts(1, 0, 1));  // the -x[2] output is a standalone negation
  }
}

TEST_CASE("printer: div") {
  tiny t;
  check_one(t.lower({t.x[0] / t.x[1]}), gen::op_kind::div, "  const T t0 = x[0] / x[1];\n  y[0] = t0;\n",
            counts(0, 1, 0));
  SECTION("division by a constant is multiplication by its reciprocal") {
    tiny u;
    const auto f = u.lower({u.x[0] / 4});
    CHECK(single_operation(f) == gen::op_kind::mul);
    CHECK(gen::print_body(f) == "  const T t0 = x[0] * T(0.25);\n  y[0] = t0;\n");
    CHECK(f.counts() == counts(1, 0, 0));
  }
  SECTION("a reciprocal") {
    tiny u;
    const auto f = u.lower({1 / u.x[0]});
    CHECK(gen::print_body(f) == "  const T t0 = T(1.0) / x[0];\n  y[0] = t0;\n");
    CHECK(f.counts() == counts(0, 1, 0));
  }
}

TEST_CASE("printer: sin, cos, tan") {
  {
    tiny t;
    check_one(t.lower({GiNaC::sin(t.x[0])}), gen::op_kind::sin, "  const T t0 = sin(x[0]);\n  y[0] = t0;\n",
              counts(0, 0, 0, {{"sin", 1}}));
  }
  {
    tiny t;
    check_one(t.lower({GiNaC::cos(t.x[0])}), gen::op_kind::cos, "  const T t0 = cos(x[0]);\n  y[0] = t0;\n",
              counts(0, 0, 0, {{"cos", 1}}));
  }
  {
    tiny t;
    check_one(t.lower({GiNaC::tan(t.x[0])}), gen::op_kind::tan, "  const T t0 = tan(x[0]);\n  y[0] = t0;\n",
              counts(0, 0, 0, {{"tan", 1}}));
  }
}

TEST_CASE("printer: sqrt") {
  tiny t;
  check_one(t.lower({GiNaC::sqrt(t.x[0])}), gen::op_kind::sqrt, "  const T t0 = sqrt(x[0]);\n  y[0] = t0;\n",
            counts(0, 0, 0, {{"sqrt", 1}}));
  SECTION("x^(-1/2) is one sqrt and one division") {
    tiny u;
    const auto f = u.lower({GiNaC::pow(u.x[0], GiNaC::numeric(-1, 2))});
    CHECK(gen::print_body(f) == "  const T t0 = sqrt(x[0]);\n  const T t1 = T(1.0) / t0;\n  y[0] = t1;\n");
    CHECK(f.counts() == counts(0, 1, 0, {{"sqrt", 1}}));
  }
}

TEST_CASE("printer: atan2") {
  tiny t;
  check_one(t.lower({GiNaC::atan2(t.x[1], t.x[0])}), gen::op_kind::atan2,
            "  const T t0 = atan2(x[1], x[0]);\n  y[0] = t0;\n", counts(0, 0, 0, {{"atan2", 1}}));
}

TEST_CASE("printer: acos, asin") {
  {
    tiny t;
    check_one(t.lower({GiNaC::acos(t.x[0])}), gen::op_kind::acos, "  const T t0 = acos(x[0]);\n  y[0] = t0;\n",
              counts(0, 0, 0, {{"acos", 1}}));
  }
  {
    tiny t;
    check_one(t.lower({GiNaC::asin(t.x[0])}), gen::op_kind::asin, "  const T t0 = asin(x[0]);\n  y[0] = t0;\n",
              counts(0, 0, 0, {{"asin", 1}}));
  }
}

TEST_CASE("a joint's closed-form sine and cosine replace sin and cos, and differentiate through its rate") {
  tiny t(3);  // x[0], x[1]: an atan2's arguments; x[2]: the angle's declared rate
  const ex y = t.x[0], x = t.x[1], qd = t.x[2];
  const ex q = t.p.name(GiNaC::atan2(y, x));
  const ex inv_r = t.p.name(GiNaC::pow(GiNaC::sqrt(t.p.name(x * x + y * y)), -1));
  t.p.set_sin_cos(q, y * inv_r, x * inv_r);
  t.p.set_derivative(q, qd);
  const ex s = t.p.sin_of(q), c = t.p.cos_of(q);
  // d/dt goes through q's declared rate, not through the definitions of y and x.
  // (dt names its result: the same temporary as the expected product, by hash-consing.)
  CHECK((t.p.dt(s) - t.p.name(c * qd)).is_zero());
  CHECK((t.p.dt(c) - t.p.name(-s * qd)).is_zero());
  const gen::ir_function f = t.lower({s, c, q});
  INFO(str(f.counts()));
  CHECK(f.counts() == counts(4, 1, 1, {{"atan2", 1}, {"sqrt", 1}}));
  std::vector<std::vector<double>> out;
  REQUIRE(f.evaluate({{0.3, -0.4, 1.0}}, out) == 0);
  CHECK(out[0][0] == Approx(0.6).epsilon(1e-15));
  CHECK(out[0][1] == Approx(-0.8).epsilon(1e-15));
  CHECK(out[0][2] == Approx(std::atan2(0.3, -0.4)).epsilon(1e-15));
  SECTION("an angle without a closed form keeps sin and cos") {
    tiny u(1);
    const ex a = u.p.name(GiNaC::atan2(u.x[0], 2));
    const gen::ir_function g = u.lower({u.p.sin_of(a), u.p.cos_of(a)});
    CHECK(g.counts() == counts(0, 0, 0, {{"atan2", 1}, {"sin", 1}, {"cos", 1}}));
  }
}

// --- constants, folding, guards, CSE, dead code ----------------------------------------

TEST_CASE("constants print with 17 significant digits") {
  CHECK(gen::print_constant(0.1) == "0.10000000000000001");
  CHECK(gen::print_constant(0.5) == "0.5");
  CHECK(gen::print_constant(2.0) == "2.0");
  CHECK(gen::print_constant(-3.0) == "-3.0");
  CHECK(gen::print_constant(1.0 / 3.0) == "0.33333333333333331");
  CHECK(gen::print_constant(1e-20) == "9.9999999999999995e-21");
  // Round trip: the printed text is the same double.
  for (double v : {0.1, 1.0 / 3.0, 0.045033320996790811, 26.542800265427999, 1e-300, 1.7976931348623157e308})
    CHECK(std::stod(gen::print_constant(v)) == v);
  CHECK_THROWS_AS(gen::print_constant(std::numeric_limits<double>::infinity()), std::logic_error);
  CHECK_THROWS_AS(gen::print_constant(std::numeric_limits<double>::quiet_NaN()), std::logic_error);

  tiny t;
  const auto f = t.lower({gen::number(0.1) * t.x[0]});
  CHECK(gen::print_body(f) == "  const T t0 = x[0] * T(0.10000000000000001);\n  y[0] = t0;\n");
}

TEST_CASE("negations fold into additions") {
  SECTION("a - b is one sub, not an add and a neg") {
    tiny t;
    const auto f = t.lower({t.x[0] - t.x[1]});
    CHECK(occurrences(gen::print_body(f), "-x") == 0);
    CHECK(f.counts() == counts(0, 0, 1));
  }
  SECTION("a - b*c is one mul and one sub") {
    tiny t;
    const auto f = t.lower({t.x[2] - t.x[0] * t.x[1]});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] * x[1];\n  const T t1 = x[2] - t0;\n  y[0] = t1;\n");
    CHECK(f.counts() == counts(1, 0, 1));
  }
  SECTION("-a * b + c: the sign of the product folds into the sum") {
    tiny t;
    const auto f = t.lower({-t.x[0] * t.x[1] + t.x[2]});
    CHECK(f.counts() == counts(1, 0, 1));
    CHECK(occurrences(gen::print_body(f), " - ") == 1);
  }
  SECTION("a constant subtracted") {
    tiny t;
    const auto f = t.lower({t.x[0] - gen::number(0.11)});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] - T(0.11);\n  y[0] = t0;\n");
    CHECK(f.counts() == counts(0, 0, 1));
  }
  SECTION("-a - b: one addition, the output negated") {
    tiny t;
    const auto f = t.lower({-t.x[0] - t.x[1]});
    CHECK(gen::print_body(f) == "  const T t0 = x[0] + x[1];\n  y[0] = -t0;\n");
    CHECK(f.counts() == counts(0, 0, 2));
  }
}

TEST_CASE("a guard prints return <status> right after the value it tests") {
  tiny t;
  const ex d = t.p.name(t.x[0] * t.x[1]);
  t.p.guard(d, true, 0.5, gen::status_leg_singular, "leg 1 is singular");
  t.p.guard(t.x[2], false, 1.0, gen::status_unreachable, "leg 2 cannot reach the vertex");
  const auto f = t.lower({d + t.x[2]});
  CHECK(gen::print_body(f) ==
        "  const T t0 = x[0] * x[1];\n"
        "  if (!(abs(t0) >= T(0.5))) return -2;  // leg 1 is singular\n"
        "  if (!(abs(x[2]) <= T(1.0))) return -1;  // leg 2 cannot reach the vertex\n"
        "  const T t1 = t0 + x[2];\n"
        "  y[0] = t1;\n");
  // abs and the comparisons are not operations of the counting rules.
  CHECK(f.counts() == counts(1, 0, 1));
  // The interpreter agrees, and writes nothing on failure.
  std::vector<std::vector<double>> out;
  CHECK(f.evaluate({{1.0, 1.0, 0.5}}, out) == 0);
  REQUIRE(out.size() == 1);
  CHECK(out[0] == std::vector<double>{1.5});
  out.clear();
  CHECK(f.evaluate({{0.1, 1.0, 0.5}}, out) == gen::status_leg_singular);
  CHECK(out.empty());
  CHECK(f.evaluate({{1.0, 1.0, -1.5}}, out) == gen::status_unreachable);
  CHECK(out.empty());
  // A NaN input is refused before any guard runs.
  CHECK(f.evaluate({{1.0, 1.0, std::nan("")}}, out) == gen::status_non_finite);
  CHECK(out.empty());
}

TEST_CASE("common subexpressions are computed once") {
  SECTION("the same product in two outputs") {
    tiny t;
    const ex a = t.x[0] * t.x[1];
    const auto f = t.lower({a + t.x[2], a - t.x[2], t.x[1] * t.x[0]});
    const std::string body = gen::print_body(f);
    INFO(body);
    CHECK(occurrences(body, "x[0] * x[1]") == 1);
    CHECK(occurrences(body, " * ") == 1);
    CHECK(f.counts() == counts(1, 0, 2));
  }
  SECTION("the same definition named twice in the program") {
    tiny t;
    const ex a = t.p.name(GiNaC::sin(t.x[0]) * t.x[1]);
    const ex b = t.p.name(t.x[1] * GiNaC::sin(t.x[0]));
    CHECK(a.is_equal(b));
    const auto f = t.lower({a * t.x[2], b + t.x[2]});
    CHECK(f.counts() == counts(2, 0, 1, {{"sin", 1}}));
  }
  SECTION("sums are shared whatever their term order") {
    tiny t;
    const ex s1 = t.p.name(t.x[0] + t.x[1]);
    const auto f = t.lower({GiNaC::sin(s1), GiNaC::cos(t.x[1] + t.x[0])});
    CHECK(f.counts() == counts(0, 0, 1, {{"cos", 1}, {"sin", 1}}));
  }
}

TEST_CASE("dead code is removed") {
  tiny t;
  const ex unused = t.p.name(GiNaC::sin(t.x[0]) * t.x[1]);
  const ex unused2 = t.p.name(unused + GiNaC::sqrt(t.x[2]));
  (void)unused2;
  const ex used = t.p.name(t.x[0] + t.x[2]);
  const auto f = t.lower({used});
  CHECK(gen::print_body(f) == "  const T t0 = x[0] + x[2];\n  y[0] = t0;\n");
  CHECK(f.counts() == counts(0, 0, 1));
  for (const auto& n : f.nodes) {
    CHECK(n.op != gen::op_kind::sin);
    CHECK(n.op != gen::op_kind::sqrt);
    CHECK(n.op != gen::op_kind::mul);
  }
  // The input array stays in the signature even where a slot is unused.
  CHECK(gen::print_parameters(f, "T") == "const T* x, T* y");
}

TEST_CASE("unsupported expressions throw std::logic_error") {
  SECTION("exp") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::exp(t.x[0])}), std::logic_error);
  }
  SECTION("log") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::log(t.x[0])}), std::logic_error);
  }
  SECTION("a symbolic exponent x^y") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::pow(t.x[0], t.x[1])}), std::logic_error);
  }
  SECTION("a fractional exponent other than +-1/2") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::pow(t.x[0], GiNaC::numeric(1, 3))}), std::logic_error);
  }
  SECTION("abs") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::abs(t.x[0])}), std::logic_error);
  }
  SECTION("a symbol that is no input") {
    tiny t;
    const GiNaC::symbol stranger("z");
    CHECK_THROWS_AS(t.lower({t.x[0] + stranger}), std::logic_error);
  }
  SECTION("a complex constant") {
    tiny t;
    CHECK_THROWS_AS(t.lower({GiNaC::I * t.x[0]}), std::logic_error);
  }
}

// --- whole functions ---------------------------------------------------------------

TEST_CASE("print_function documents inputs, outputs and counts") {
  gen::program p;
  const auto x = p.input("x", 2, "the input (m)");
  const auto w = p.input("w", 1, "a weight (kg)");
  p.output("y", {p.name(GiNaC::sin(x[0]) * w[0] + x[1])}, "the output (N)");
  p.output("z", {x[1] / x[0]}, "a ratio (1)");
  const auto f = gen::lower(p, "demo", "A demonstration.");
  const std::string text = gen::print_function(f);
  INFO(text);
  const std::string head =
      "// demo: A demonstration.\n"
      "// Inputs:\n"
      "//   x[2]: the input (m)\n"
      "//   w[1]: a weight (kg)\n"
      "// Outputs:\n"
      "//   y[1]: the output (N)\n"
      "//   z[1]: a ratio (1)\n"
      "// Operations: mul 1, div 1, add 1, sin 1.\n"
      "// Checks first: 3 isfinite on the input elements (not counted).\n"
      "template <class T>\n"
      "int demo(const T* x, const T* w, T* y, T* z) {\n";
  CHECK(text.substr(0, head.size()) == head);
  CHECK(text.find(gen::print_body(f)) != std::string::npos);
  // Every input element is tested before the first statement of the body.
  const std::string checks =
      "  for (int k = 0; k < 2; ++k)\n    if (!isfinite(x[k])) return -6;  // non-finite input x\n"
      "  for (int k = 0; k < 1; ++k)\n    if (!isfinite(w[k])) return -6;  // non-finite input w\n";
  CHECK(text.find(checks + gen::print_body(f)) != std::string::npos);
  const std::string tail = "  return 0;\n}\n";
  REQUIRE(text.size() > tail.size());
  CHECK(text.substr(text.size() - tail.size()) == tail);
  CHECK(gen::print_parameters(f, "double") == "const double* x, const double* w, double* y, double* z");
}

TEST_CASE("every call the printer can emit is brought in from std") {
  // The generated code calls the math functions unqualified (for ADL on a
  // user scalar); for float and double they must come from <cmath>'s std
  // overloads, not from whatever ::tan a C library happens to declare.
  gen::program p;
  const auto x = p.input("x", 1, "");
  p.output("y", {GiNaC::sin(x[0]), GiNaC::cos(x[0]), GiNaC::tan(x[0]), GiNaC::sqrt(x[0]), GiNaC::atan2(x[0], 2 * x[0]),
                 GiNaC::acos(x[0]), GiNaC::asin(x[0])},
           "");
  const std::string text = gen::print_function(gen::lower(p, "calls", ""));
  for (const char* fn : {"abs", "isfinite", "sin", "cos", "tan", "sqrt", "atan2", "acos", "asin"}) {
    INFO(fn);
    CHECK(text.find(std::string("  using std::") + fn + ";\n") != std::string::npos);
  }
}

// The first line where two texts differ, for a readable failure.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t line = 1, start = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (a[k] != b[k]) {
      const std::size_t ea = a.find('\n', start), eb = b.find('\n', start);
      return "line " + std::to_string(line) + ":\n  first:  " + a.substr(start, ea - start) + "\n  second: " +
             b.substr(start, eb - start);
    }
    if (a[k] == '\n') {
      ++line;
      start = k + 1;
    }
  }
  return a.size() == b.size() ? "identical" : "one is a prefix of the other";
}

TEST_CASE("lowering and printing are deterministic within a process") {
  const auto mech = gen::load_mechanism("configs/mepam.yaml");
  const auto ref = gen::compute_reference_values(mech);
  for (auto mode : {gen::emission_mode::fixed, gen::emission_mode::inertia, gen::emission_mode::geometry}) {
    for (const char* name : {"igm", "kinematics", "idm_ki_full"}) {
      INFO(gen::mode_name(mode) << " " << name);
      const auto a = gen::build_function(mech, name, mode, ref);
      const auto b = gen::build_function(mech, name, mode, ref);
      const std::string ta = gen::print_function(a.ir), tb = gen::print_function(b.ir);
      INFO("counts " << str(a.ir.counts()) << " then " << str(b.ir.counts()));
      INFO("first difference at " << first_difference(ta, tb));
      CHECK(ta == tb);
    }
  }
  // A tiny program built twice, other symbols created in between (GiNaC's
  // term order follows symbol serial numbers; the printed text must not).
  auto build = [] {
    gen::program p;
    const auto x = p.input("x", 3, "");
    const ex a = p.name(x[1] * x[2] - x[0]);
    const ex b = p.name(GiNaC::cos(x[0]) + a * x[1]);
    p.output("y", {b * a, b - x[0], x[2] + x[1] + x[0]}, "");
    return gen::print_body(gen::lower(p, "f", ""));
  };
  const std::string first = build();
  std::vector<GiNaC::symbol> noise;
  for (int k = 0; k < 50; ++k) noise.emplace_back("noise");
  CHECK(build() == first);
}

TEST_CASE("the sign GiNaC gives a sum inside a product does not change the lowered code") {
  // The cosine of the elbow angle of a 2R leg in geometry mode,
  // cb = (rr - d2^2 - d3^2) / (2 d2 d3): GiNaC may hold it as
  // -1/2 (d2^2 + d3^2 - rr) / (d2 d3) instead, depending on the symbols' hash
  // order, which varies with the symbols created before (and, through the
  // hash seed, from process to process). The lowered code must not follow.
  auto build = [](int noise_count) {
    std::vector<GiNaC::symbol> noise(static_cast<std::size_t>(noise_count));
    gen::program p;
    const auto x = p.input("x", 3, "");  // rr, d2, d3
    const ex cb = p.name((x[0] - x[1] * x[1] - x[2] * x[2]) * GiNaC::pow(2 * x[1] * x[2], -1));
    p.guard(cb, false, 1.0, gen::status_unreachable, "unreachable");
    p.output("y", {GiNaC::acos(cb), x[1] + x[2] * cb}, "");
    return gen::lower(p, "f", "");
  };
  const gen::ir_function reference = build(0);
  const std::string text = gen::print_body(reference);
  for (int k = 1; k <= 12; ++k) {
    const gen::ir_function f = build(7 * k);
    INFO("with " << 7 * k << " symbols created before: counts " << str(f.counts()) << ", first "
                 << str(reference.counts()) << "\nfirst difference at " << first_difference(text, gen::print_body(f)));
    CHECK(gen::print_body(f) == text);
  }
}
