// Recursive-descent parser for the config expression grammar. Written by hand
// (rather than with GiNaC's parser) so that only the documented grammar is
// accepted and every refusal names the offending token.
#include "pkmdyn/generator/expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

namespace pkmdyn::gen {

namespace {

enum class token_kind { number, name, op, end };

struct token {
  token_kind kind = token_kind::end;
  std::string text;        // as written
  std::size_t column = 0;  // 1-based, for messages
  GiNaC::ex value;         // numbers only
};

const char* const function_names[] = {"sin", "cos", "tan", "sqrt"};

bool is_function_name(const std::string& name) {
  for (const char* f : function_names) {
    if (name == f) return true;
  }
  return false;
}

// Deep nesting would otherwise exhaust the stack on hostile input.
constexpr int max_depth = 200;
// Keeps 10^k within what a double can represent, with margin.
constexpr long max_decimal_exponent = 400;
// GiNaC evaluates a rational raised to a rational exactly (and distributes
// integer powers over products), so "7^9999999" would take minutes and
// gigabytes before to_double could refuse it. A power whose exact value could
// need more bits than this is refused first; 10^400, which to_double refuses
// as out of range, needs about 1330.
constexpr double max_power_bits = 100000;

// Bit length of the largest numerator or denominator in `e` (1 at least).
double largest_numeric_bits(const GiNaC::ex& e) {
  double bits = 1;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (!GiNaC::is_a<GiNaC::numeric>(*it)) continue;
    const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(*it);
    for (const GiNaC::numeric& part : {n.real(), n.imag()}) {
      if (!part.is_rational()) continue;  // floats are never built from config text
      bits = std::max({bits, static_cast<double>(part.numer().int_length()),
                       static_cast<double>(part.denom().int_length())});
    }
  }
  return bits;
}

// True when `e` is zero or evaluates to zero (0^pi, sin(1)^2+cos(1)^2-1): GiNaC
// throws from evalf on a division by such a value, and leaks memory when it does.
bool zero_valued(const GiNaC::ex& e) {
  if (e.is_zero()) return true;
  const GiNaC::ex v = e.evalf();
  return GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_zero();
}

// 0, 1, -1, I, -I: any power of these stays as small.
bool is_unit_or_zero(const GiNaC::ex& e) {
  if (!GiNaC::is_a<GiNaC::numeric>(e)) return false;
  const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(e);
  return n.is_zero() || (n * n).is_equal(GiNaC::numeric(1)) || (n * n).is_equal(GiNaC::numeric(-1));
}

class parser {
 public:
  parser(const std::string& text, const constant_table& constants) : text_(text), constants_(constants) {}

  GiNaC::ex parse() {
    tokenize();
    if (tokens_.size() == 1) fail("empty expression");
    GiNaC::ex e = expr(0);
    if (peek().kind != token_kind::end) {
      fail("unexpected " + describe(peek()) + " (expected an operator or the end)");
    }
    return e;
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw expression_error("bad expression \"" + text_ + "\": " + reason);
  }

  static std::string describe(const token& t) {
    if (t.kind == token_kind::end) return "end of expression";
    return "'" + t.text + "' at column " + std::to_string(t.column);
  }

  // Exact value of a decimal literal: mantissa digits times a power of ten.
  GiNaC::numeric decimal_value(const std::string& int_part, const std::string& frac_part, long exponent,
                               std::size_t column, const std::string& literal) const {
    std::string digits = int_part + frac_part;
    std::size_t nz = digits.find_first_not_of('0');
    digits = nz == std::string::npos ? "0" : digits.substr(nz);
    const long scale = exponent - static_cast<long>(frac_part.size());
    // Decimal exponent of the leading digit: what decides whether a double can hold it.
    const long magnitude = scale + static_cast<long>(digits.size()) - 1;
    if (digits != "0" &&
        (magnitude > max_decimal_exponent || magnitude < -max_decimal_exponent || scale < -10 * max_decimal_exponent)) {
      fail("number '" + literal + "' at column " + std::to_string(column) + " is out of range");
    }
    GiNaC::numeric mantissa(digits.c_str());
    GiNaC::numeric ten(10);
    return mantissa * ten.power(GiNaC::numeric(scale));
  }

  void tokenize() {
    std::size_t i = 0;
    const std::size_t n = text_.size();
    auto digit = [&](std::size_t k) { return k < n && std::isdigit(static_cast<unsigned char>(text_[k])); };
    while (i < n) {
      const char c = text_[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      token t;
      t.column = i + 1;
      if (digit(i) || (c == '.' && digit(i + 1))) {
        const std::size_t start = i;
        std::string int_part, frac_part;
        while (digit(i)) int_part += text_[i++];
        if (i < n && text_[i] == '.') {
          ++i;
          while (digit(i)) frac_part += text_[i++];
        }
        long exponent = 0;
        if (i < n && (text_[i] == 'e' || text_[i] == 'E')) {
          std::size_t k = i + 1;
          bool negative = false;
          if (k < n && (text_[k] == '+' || text_[k] == '-')) negative = text_[k++] == '-';
          if (!digit(k)) {
            fail("malformed number '" + text_.substr(start, k - start) + "' at column " + std::to_string(t.column) +
                 " (exponent without digits)");
          }
          std::string exp_digits;
          while (digit(k)) exp_digits += text_[k++];
          if (exp_digits.size() > 6)
            exponent = max_decimal_exponent * 10;  // rejected below
          else
            exponent = std::stol(exp_digits);
          if (negative) exponent = -exponent;
          i = k;
        }
        t.kind = token_kind::number;
        t.text = text_.substr(start, i - start);
        t.value = decimal_value(int_part, frac_part, exponent, t.column, t.text);
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        const std::size_t start = i;
        while (i < n && (std::isalnum(static_cast<unsigned char>(text_[i])) || text_[i] == '_')) ++i;
        t.kind = token_kind::name;
        t.text = text_.substr(start, i - start);
      } else if (c == '+' || c == '-' || c == '*' || c == '/' || c == '^' || c == '(' || c == ')' || c == ',') {
        // ',' is a token only so that "atan2(1, 2)" is refused for its name.
        t.kind = token_kind::op;
        t.text = std::string(1, c);
        ++i;
      } else {
        fail("unexpected character '" + std::string(1, c) + "' at column " + std::to_string(t.column));
      }
      tokens_.push_back(std::move(t));
    }
    token end;
    end.column = n + 1;
    tokens_.push_back(end);
  }

  const token& peek() const { return tokens_[pos_]; }
  bool at_op(const char* op) const { return peek().kind == token_kind::op && peek().text == op; }
  const token& next() { return tokens_[pos_++]; }

  void enter(int depth) const {
    if (depth > max_depth) fail("expression nested too deeply");
  }

  GiNaC::ex expr(int depth) {
    enter(depth);
    GiNaC::ex e = term(depth);
    while (at_op("+") || at_op("-")) {
      const bool minus = next().text == "-";
      GiNaC::ex rhs = term(depth);
      e = minus ? e - rhs : e + rhs;
    }
    return e;
  }

  GiNaC::ex term(int depth) {
    GiNaC::ex e = unary(depth);
    while (at_op("*") || at_op("/")) {
      const token op = next();
      GiNaC::ex rhs = unary(depth);
      if (op.text == "*") {
        e = e * rhs;
      } else {
        if (zero_valued(rhs)) fail("division by zero at column " + std::to_string(op.column));
        e = e / rhs;
      }
    }
    return e;
  }

  GiNaC::ex unary(int depth) {
    enter(depth);
    if (at_op("-")) {
      next();
      return -unary(depth + 1);
    }
    if (at_op("+")) {
      next();
      return unary(depth + 1);
    }
    return power(depth);
  }

  GiNaC::ex power(int depth) {
    GiNaC::ex base = primary(depth);
    if (!at_op("^")) return base;
    const token caret = next();
    bool negative = false;
    if (at_op("-")) {
      next();
      negative = true;
    }
    GiNaC::ex exponent = primary(depth);
    if (negative) exponent = -exponent;
    if (at_op("^")) {
      fail("'^' at column " + std::to_string(peek().column) +
           " follows another '^': a^b^c is ambiguous, write the parentheses: (a^b)^c or a^(b^c)");
    }
    // The exponent's value; a symbolic one (2^(pi*10^300), 0^-sqrt(2)) is
    // checked by its value too: CLN's floating-point power silently gives 1 for
    // the first, and GiNaC leaks memory when it throws on the second.
    const GiNaC::ex k = GiNaC::is_a<GiNaC::numeric>(exponent) ? exponent : exponent.evalf();
    if (zero_valued(base)) {
      if (!(GiNaC::is_a<GiNaC::numeric>(k) && GiNaC::ex_to<GiNaC::numeric>(k).is_positive()))
        fail("zero raised to a non-positive power at column " + std::to_string(caret.column));
      if (base.is_zero()) return 0;  // GiNaC keeps 0^pi unevaluated, so that 1/0^pi got past the division check
    }
    // An upper bound on the bits of the exact result, for numeric and symbolic bases alike.
    if (GiNaC::is_a<GiNaC::numeric>(k) && !is_unit_or_zero(base)) {
      const double magnitude = GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(k)).to_double();
      if (!(magnitude * largest_numeric_bits(base) <= max_power_bits)) {
        fail("'^' at column " + std::to_string(caret.column) +
             ": the power is too large to evaluate (its exact value could exceed " +
             std::to_string(static_cast<long>(max_power_bits)) + " bits)");
      }
    }
    return GiNaC::pow(base, exponent);
  }

  GiNaC::ex primary(int depth) {
    const token t = next();
    if (t.kind == token_kind::number) return t.value;
    if (t.kind == token_kind::op && t.text == "(") {
      GiNaC::ex e = expr(depth + 1);
      if (!at_op(")")) {
        fail("expected ')' to close the '(' at column " + std::to_string(t.column) + ", got " + describe(peek()));
      }
      next();
      return e;
    }
    if (t.kind == token_kind::name) {
      const bool call = at_op("(");
      if (is_function_name(t.text)) {
        if (!call) fail("function '" + t.text + "' at column " + std::to_string(t.column) + " must be followed by '('");
        next();  // '('
        GiNaC::ex arg = expr(depth + 1);
        if (at_op(","))
          fail("unexpected ',' at column " + std::to_string(peek().column) + ": '" + t.text + "' takes one argument");
        if (!at_op(")")) {
          fail("expected ')' to close the call of '" + t.text + "' at column " + std::to_string(t.column) + ", got " +
               describe(peek()));
        }
        next();
        if (t.text == "sin") return GiNaC::sin(arg);
        if (t.text == "cos") return GiNaC::cos(arg);
        if (t.text == "tan") return GiNaC::tan(arg);
        return GiNaC::sqrt(arg);
      }
      if (call) {
        fail("function '" + t.text + "' at column " + std::to_string(t.column) +
             " is not allowed (allowed: sin, cos, tan, sqrt)");
      }
      if (t.text == "pi") return GiNaC::Pi;
      auto it = constants_.find(t.text);
      if (it != constants_.end()) {
        nodes_ += expression_size(it->second, max_expression_nodes);
        if (nodes_ > max_expression_nodes) {
          fail("too large: with the named constants it uses (here '" + t.text + "' at column " +
               std::to_string(t.column) + ") it has more than " + std::to_string(max_expression_nodes) + " terms");
        }
        return it->second;
      }
      std::string known = "pi";
      for (const auto& kv : constants_) known += ", " + kv.first;
      fail("unknown name '" + t.text + "' at column " + std::to_string(t.column) + " (known names: " + known + ")");
    }
    if (t.kind == token_kind::end) fail("unexpected end of expression (expected a number, a name or '(')");
    fail("unexpected " + describe(t) + " (expected a number, a name or '(')");
  }

  const std::string& text_;
  const constant_table& constants_;
  std::vector<token> tokens_;
  std::size_t pos_ = 0;
  std::size_t nodes_ = 0;  // of the named constants used so far (tokens are bounded by the text)
};

}  // namespace

GiNaC::ex parse_expression(const std::string& text, const constant_table& constants) {
  try {
    return parser(text, constants).parse();
  } catch (const expression_error&) {
    throw;
  } catch (const std::exception& e) {
    // GiNaC refuses some values while evaluating (e.g. tan(pi/2)).
    throw expression_error("bad expression \"" + text + "\": " + e.what());
  }
}

double to_double(const GiNaC::ex& e) {
  auto text = [&] {
    std::ostringstream s;
    s << e;
    return s.str();
  };
  GiNaC::numeric n;
  try {
    // Rationals convert directly: correctly rounded, so "0.1" gives 0.1.
    GiNaC::ex v = GiNaC::is_a<GiNaC::numeric>(e) ? e : e.evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw expression_error("'" + text() + "' is not a number");
    n = GiNaC::ex_to<GiNaC::numeric>(v);
  } catch (const expression_error&) {
    throw;
  } catch (const std::exception& ex) {
    throw expression_error("'" + text() + "' cannot be evaluated: " + ex.what());
  }
  if (!n.is_real()) throw expression_error("'" + text() + "' is not a real number");
  const double d = n.to_double();
  if (!std::isfinite(d)) throw expression_error("'" + text() + "' is out of the range of a double");
  return d;
}

std::size_t expression_size(const GiNaC::ex& e, std::size_t limit) {
  std::size_t n = 0;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end() && n <= limit; ++it) ++n;
  return n;
}

bool is_identifier(const std::string& name) {
  if (name.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

bool is_reserved_name(const std::string& name) { return name == "pi" || is_function_name(name); }

}  // namespace pkmdyn::gen
