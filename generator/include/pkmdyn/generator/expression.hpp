// The restricted expression grammar of config number fields (interfaces.md
// section 1): numbers, pi, named constants, + - * / ^, unary minus, parentheses
// and sin cos tan sqrt. Decimal literals become exact rationals so that the
// generator can keep exact structure (0.137 -> 137/1000, 1e-6 -> 1/1000000).
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>

namespace pkmdyn::gen {

// A refused expression. what() names the expression and the offending token;
// the caller prefixes file:line: key.
struct expression_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using constant_table = std::map<std::string, GiNaC::ex>;

// Grammar (precedence low to high; ^ binds tighter than unary minus):
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ['^' ['-'] primary]     (a^b^c is refused)
//   primary := number | 'pi' | constant | func '(' expr ')' | '(' expr ')'
//   func    := sin | cos | tan | sqrt
// Throws expression_error.
GiNaC::ex parse_expression(const std::string& text, const constant_table& constants = {});

// Bound on the tree of one expression, a named constant counted at each use
// (parse_expression refuses more). Constants defined from the ones before them
// (c2: c1 + sin(c1), ...) double at each step, and GiNaC evaluates a shared
// subtree once per use: forty such lines took longer than anyone would wait.
constexpr std::size_t max_expression_nodes = 1000;

// Nodes of the tree of `e`, a shared subtree counted at each use; counts no
// further than limit + 1, so it costs O(limit) at most.
std::size_t expression_size(const GiNaC::ex& e, std::size_t limit);

// Numeric value of an expression without free symbols; throws expression_error
// when it is not a finite real number.
double to_double(const GiNaC::ex& e);

// True for [A-Za-z_][A-Za-z0-9_]*.
bool is_identifier(const std::string& name);

// Names a constant may not take: pi and the function names.
bool is_reserved_name(const std::string& name);

}  // namespace pkmdyn::gen
