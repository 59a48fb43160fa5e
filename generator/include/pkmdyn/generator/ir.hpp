// The intermediate representation every generated function goes through:
// binary straight-line code, hash-consed (common subexpressions share a node),
// pruned to what the outputs and guards need, counted, evaluated and printed.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "pkmdyn/generator/slp.hpp"

namespace pkmdyn::gen {

enum class op_kind { input, constant, add, sub, neg, mul, div, sin, cos, tan, sqrt, atan2, acos, asin };

const char* op_name(op_kind k);

struct ir_node {
  op_kind op = op_kind::constant;
  int a = -1, b = -1;   // operand nodes (earlier in the list)
  double value = 0.0;   // constant
  int array = -1, slot = -1;  // input
};

// A node reference whose sign folds into its consumer (so negations are free
// where an addition can absorb them).
struct ir_ref {
  int node = -1;
  bool negated = false;
};

struct ir_array {
  std::string name;
  std::string doc;
  std::vector<ir_ref> values;  // outputs only
  std::size_t size = 0;
};

struct ir_guard {
  int node = -1;
  bool at_least = true;
  double threshold = 0.0;  // the criterion's, in exact arithmetic
  int status = 0;
  std::string reason;
  bool absolute = true;
  int protects = -1;  // node the check guards; the check is dropped with it
  double home = 0.0;  // |home value| of a relative criterion; 0: a fixed limit
  double amplification = 0.0;  // guard_threshold::amplification
  double rounding = guard_rounding;  // guard_threshold::rounding
  // With a node, the code compares with threshold_in(epsilon) times its value
  // (slp_guard::scale); the check comes after both nodes (checked_at).
  ir_ref scale{};

  // The threshold the code in a precision of machine epsilon `epsilon`
  // compares with: max(threshold, home * r) where r solves
  // r = guard_margin * epsilon * (rounding + amplification / r), i.e.
  // about max(guard_margin rounding epsilon, sqrt(guard_margin amplification epsilon));
  // with a scale, the factor of the scale's value.
  double threshold_in(double epsilon) const;
  // The node after which the check runs: the later of `node` and the scale's.
  int checked_at() const { return std::max(node, scale.node); }
};

struct op_counts {
  long mul = 0, div = 0, add = 0;
  std::map<std::string, long> calls;
  bool operator==(const op_counts& o) const {
    return mul == o.mul && div == o.div && add == o.add && calls == o.calls;
  }
};

struct ir_function {
  std::string name;
  std::string doc;
  std::vector<ir_array> inputs;
  std::vector<ir_array> outputs;
  std::vector<ir_node> nodes;  // topological order
  std::vector<ir_guard> guards;

  op_counts counts() const;
  // Elements of all input arrays: the isfinite checks every function opens with.
  std::size_t input_elements() const;
  // Runs the program in double (the guards at threshold_in(double's epsilon));
  // returns the status, fills outputs (one vector per output
  // array) only on success. A non-finite input element returns
  // status_non_finite before anything is computed.
  int evaluate(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const;
};

// Lowers an SLP to IR with common-subexpression elimination, then drops the
// nodes no output or guard needs. Term order is canonical (it follows the
// program's own input and temporary numbering, never GiNaC's hash order), so
// the result is the same in every process.
ir_function lower(const program& p, const std::string& name, const std::string& doc);

}  // namespace pkmdyn::gen
