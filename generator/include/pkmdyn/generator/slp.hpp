// The straight-line program (SLP) under construction: GiNaC is used one
// recursion step at a time. Every non-trivial value a derivation step produces
// is given a fresh temporary symbol by `name`, so expressions never grow past
// one step and the recorded definitions already form straight-line code.
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pkmdyn/status.hpp"

namespace pkmdyn::gen {

using GiNaC::ex;

using vec3 = std::array<ex, 3>;
using mat3 = std::array<ex, 9>;  // row-major

// A named input array of the generated function (e.g. "q", 9 entries).
struct slp_input {
  std::string name;
  std::string doc;  // shape, frame, unit
  std::vector<ex> symbols;
};

struct slp_output {
  std::string name;
  std::string doc;
  std::vector<ex> values;
};

// A relative guard's threshold in a precision is never below the value at
// which the guarded quantity's rounding error is 1/guard_margin of it, the
// error being at most eps * home * (rounding + amplification * home / |value|),
// rounding guard_rounding unless the guard says otherwise (docs/conventions.md;
// tests/precision_thresholds_test.cpp measures both terms).
inline constexpr double guard_margin = 64.0;
inline constexpr double guard_rounding = 64.0;

// The limit of a check. `value`: the criterion's threshold (a fraction of the
// guarded quantity's home value, or a fixed limit). `home`: that home value's
// magnitude, for a relative criterion (0 for a fixed limit such as |cos| <= 1
// or a range): each precision raises the threshold to at least a multiple of
// its epsilon times `home` (ir_guard::threshold_in). `amplification`: how
// much more rounding error the quantity carries close to zero (epsilons of
// `home` times home / |value|), 0 where it stays bounded. `rounding`: the
// epsilons of `home` it carries where it stays bounded. A guard with a
// `scale` (slp_guard) compares with a multiple of that value of the program
// instead: home 1, `value` the criterion as a fraction of the scale.
struct guard_threshold {
  double value = 0.0;
  double home = 0.0;
  double amplification = 0.0;
  double rounding = guard_rounding;
  // Implicit from a number: a fixed limit.
  guard_threshold(double v = 0.0, double h = 0.0, double a = 0.0, double r = guard_rounding)
      : value(v), home(h), amplification(a), rounding(r) {}
  bool operator==(const guard_threshold& o) const {
    return value == o.value && home == o.home && amplification == o.amplification && rounding == o.rounding;
  }
};

// A runtime check the generated code performs before it goes on: returns
// `status` unless |value| >= threshold (at_least) or |value| <= threshold
// (at most); without `absolute`, the signed value is compared. With a nonzero
// `scale`, the threshold is threshold times the value of `scale` (e.g. an LDL^T
// pivot against its matrix's diagonal entry).
struct slp_guard {
  ex value;
  bool at_least = true;
  guard_threshold threshold;
  int status = 0;
  std::string reason;
  bool absolute = true;
  // The value the check keeps from going wrong (e.g. 1/det): when nothing
  // needs it, the check goes with it. Zero: always checked.
  ex protects = 0;
  ex scale = 0;
};

// Status codes of every generated function (interfaces.md section 4): the
// generator's names for the codes of common/include/pkmdyn/status.hpp.
enum status_code : int {
  status_ok = model_ok,
  status_unreachable = model_unreachable,
  status_leg_singular = model_leg_singular,
  status_parallel_singular = model_parallel_singular,
  status_out_of_range = model_out_of_range,
  status_inertia_singular = model_inertia_singular,
  status_non_finite = model_non_finite_input,  // an input element is NaN or infinite; checked first
};

class program {
 public:
  program() = default;
  program(const program&) = delete;
  program& operator=(const program&) = delete;

  // Declares an input array of n scalars, in creation order.
  std::vector<ex> input(const std::string& name, std::size_t n, const std::string& doc);
  // A temporary for e unless e is a number, a symbol or a number times a symbol.
  // Identical definitions share one temporary (hash-consing).
  ex name(const ex& e);
  vec3 name(const vec3& v);
  mat3 name(const mat3& m);

  void output(const std::string& name, std::vector<ex> values, const std::string& doc);
  void guard(const ex& value, bool at_least, guard_threshold threshold, int status, const std::string& reason,
             bool absolute = true, const ex& protects = 0, const ex& scale = 0);

  // Time derivative of e along the motion: d/dt of every symbol it holds.
  // Inputs get their derivative from set_derivative; undeclared ones throw.
  ex dt(const ex& e);
  void set_derivative(const ex& symbol, const ex& derivative);
  void set_constant(const ex& symbol) { set_derivative(symbol, 0); }

  // Sine and cosine of a joint angle in closed form (a leg type's inverse
  // geometry has them as ratios of values it computed): sin_of and cos_of
  // then name those instead of calling sin and cos of the angle, and dt of
  // what they return is cos q dt(q) and -sin q dt(q), so a joint rate declared
  // for q stays the one rate used.
  void set_sin_cos(const ex& angle, const ex& sine, const ex& cosine);
  ex sin_of(const ex& angle);
  ex cos_of(const ex& angle);

  struct temporary {
    ex symbol;
    ex definition;
  };
  const std::vector<slp_input>& inputs() const { return inputs_; }
  const std::vector<temporary>& temporaries() const { return temps_; }
  const std::vector<slp_output>& outputs() const { return outputs_; }
  const std::vector<slp_guard>& guards() const { return guards_; }
  // Definition of a temporary symbol, or the symbol itself for an input.
  bool is_temporary(const ex& s) const;
  // The value of e when it depends on no input (through its temporaries).
  std::optional<double> constant_value(const ex& e) const;
  // e written out through its temporaries and expanded, where that is a
  // combination of at most max_terms inputs with numeric coefficients (a
  // vertex offset B_R_P r_P): combinations of such values then collect their
  // coefficients, which the named temporaries would hide.
  std::optional<ex> linear_form(const ex& e, std::size_t max_terms) const;

 private:
  ex intern(const ex& e);

  std::vector<slp_input> inputs_;
  std::vector<temporary> temps_;
  std::vector<slp_output> outputs_;
  std::vector<slp_guard> guards_;
  std::map<ex, ex, GiNaC::ex_is_less> memo_;         // definition -> temporary
  std::map<ex, std::size_t, GiNaC::ex_is_less> temp_index_;  // temporary -> index
  std::map<ex, ex, GiNaC::ex_is_less> derivative_;   // symbol -> d/dt
  std::map<ex, std::pair<ex, ex>, GiNaC::ex_is_less> sin_cos_;  // angle -> (sin, cos)
  struct trig_of {
    ex angle;
    bool is_sin;
  };
  std::map<ex, trig_of, GiNaC::ex_is_less> trig_;  // temporary sin_of/cos_of returned -> its angle
  ex trig_value(const ex& angle, bool is_sin);
};

// Small vector algebra on GiNaC values; nothing is named here, the caller
// names the result of each step.
vec3 operator+(const vec3& a, const vec3& b);
vec3 operator-(const vec3& a, const vec3& b);
vec3 operator*(const ex& s, const vec3& a);
vec3 cross(const vec3& a, const vec3& b);
ex dot(const vec3& a, const vec3& b);
vec3 mul(const mat3& m, const vec3& v);     // m v
vec3 mul_t(const mat3& m, const vec3& v);   // m^T v
mat3 mul(const mat3& a, const mat3& b);
vec3 column(const mat3& m, int c);
mat3 identity3();

// A double as a GiNaC number: exact integers stay exact so that structural
// zeros and ones fold.
ex number(double v);

}  // namespace pkmdyn::gen
