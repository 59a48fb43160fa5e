// A scalar type that counts the arithmetic the generated code performs, by the
// counting rules of interfaces.md section 4, so that the "// Operations:"
// comments and opcounts.json can be re-counted on the emitted code itself:
//  - binary + and - count one `add` each, a standalone unary minus counts one
//    `add` too (the printer only emits one where no addition could absorb it);
//  - binary * counts one `mul`, / one `div`;
//  - sin, cos, tan, sqrt, atan2, acos, asin count one call each, by name;
//  - abs and the comparisons of the guards are free (not operations of the
//    rules), so are copies and the construction of a literal, T(0.5);
//  - negating a literal, -T(0.5), is a constant too (the printer writes a
//    negated constant output that way), so it is free.
// The functions are free functions in this namespace, found by ADL from the
// generated code's unqualified calls.
#pragma once

#include <cmath>
#include <map>
#include <string>

namespace pkmdyn::test {

struct operation_tally {
  long add = 0, mul = 0, div = 0;
  std::map<std::string, long> calls;
  void reset() { *this = operation_tally{}; }
};

inline operation_tally& tally() {
  static operation_tally t;
  return t;
}

class counting {
 public:
  counting() = default;
  explicit counting(double v) : v_(v), literal_(true) {}

  double value() const { return v_; }
  bool literal() const { return literal_; }

  static counting computed(double v) {
    counting c;
    c.v_ = v;
    c.literal_ = false;
    return c;
  }

 private:
  double v_ = 0.0;
  bool literal_ = false;
};

inline counting operator+(const counting& a, const counting& b) {
  ++tally().add;
  return counting::computed(a.value() + b.value());
}
inline counting operator-(const counting& a, const counting& b) {
  ++tally().add;
  return counting::computed(a.value() - b.value());
}
inline counting operator-(const counting& a) {
  if (a.literal()) return counting(-a.value());
  ++tally().add;
  return counting::computed(-a.value());
}
inline counting operator*(const counting& a, const counting& b) {
  ++tally().mul;
  return counting::computed(a.value() * b.value());
}
inline counting operator/(const counting& a, const counting& b) {
  ++tally().div;
  return counting::computed(a.value() / b.value());
}

inline bool operator>=(const counting& a, const counting& b) { return a.value() >= b.value(); }
inline bool operator<=(const counting& a, const counting& b) { return a.value() <= b.value(); }

// Free, like the comparisons: the non-finite input checks.
inline bool isfinite(const counting& a) { return std::isfinite(a.value()); }

// Free: abs only appears in the guards.
inline counting abs(const counting& a) { return counting::computed(std::fabs(a.value())); }

#define PKMDYN_COUNTING_CALL(fn)                       \
  inline counting fn(const counting& a) {              \
    ++tally().calls[#fn];                              \
    return counting::computed(std::fn(a.value()));     \
  }
PKMDYN_COUNTING_CALL(sin)
PKMDYN_COUNTING_CALL(cos)
PKMDYN_COUNTING_CALL(tan)
PKMDYN_COUNTING_CALL(sqrt)
PKMDYN_COUNTING_CALL(acos)
PKMDYN_COUNTING_CALL(asin)
#undef PKMDYN_COUNTING_CALL

inline counting atan2(const counting& y, const counting& x) {
  ++tally().calls["atan2"];
  return counting::computed(std::atan2(y.value(), x.value()));
}

}  // namespace pkmdyn::test
