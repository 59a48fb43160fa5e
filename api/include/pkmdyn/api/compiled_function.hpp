// A generated function evaluated through its compiled code, behind the same
// api::evaluator as the interpreter. It is built from the function's entry
// point and the metadata the generated code carries (the constexpr
// <function>_signature, or the extern "C" _n_in/_name_in/_size_in/_n_out/
// _name_out/_size_out), checked against the api::model derived from the config.
// The adaptors are templates here, so pkmdyn::api links no generated code; the
// caller links the library that defines the entry point (e.g. generated_mepam).
//
//   const api::model f = api::derive(m, function_spec::from_name("regressor_base", emission_mode::fixed));
//   const api::compiled_function c = PKMDYN_COMPILE_CPP(f, pkmdyn::mepam::fixed, regressor_base);
//   const api::compiled_function d = PKMDYN_COMPILE_C(f, pkmdyn_mepam_regressor_base);
//
// The metadata give the arrays' names and sizes, not the constants a fixed-mode
// function folds in: code generated from another config of the same shape passes
// the check. Two functions of the same arrays (pipeline_ki_base and
// pipeline_noc_full) are told apart by the entry point's name, which the macros
// pass and the bare compile<Signature>(f, fn) does not.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pkmdyn/api.hpp"
#include "pkmdyn/api/evaluator.hpp"
#include "pkmdyn/errors.hpp"

namespace pkmdyn::api {

// The arrays of a compiled function as its metadata declare them, in the order
// of its parameters: input names and sizes (doubles), then output ones; and the
// name of its entry point when known: the function's ("regressor_base") or the C
// symbol's ("pkmdyn_mepam_regressor_base"), "" when unknown.
struct compiled_signature {
  std::vector<std::string> name_in, name_out;
  std::vector<long> size_in, size_out;
  std::string entry;
};

// The compiled code does not take the arrays the model does. what():
// "<function>: compiled code: <input|output> <argument>: <reason>" (e.g.
// "regressor_base: compiled code: input R: 9 values in the model, 3 in the
// compiled code"); `argument` is "" when the entry point is another function's
// or its parameter counts disagree with its own metadata.
struct signature_mismatch : input_error {
  signature_mismatch(const std::string& function, const std::string& argument, const std::string& reason);
  std::string function, argument;
};

// One call of the compiled code: in[k] points to inputs()[k].size doubles,
// out[k] to outputs()[k].size; returns the generated code's status (0 ok).
using compiled_entry = std::function<int(const double* const* in, double* const* out)>;

class compiled_function final : public evaluator {
 public:
  // Takes f's spec, name and arguments (it keeps no reference to f) after
  // checking `signature` against them: the entry point's name, when given, is
  // f's name or ends with "_" + f's name; the same number of inputs and
  // outputs, and each array's name and size, in order. signature_mismatch
  // naming f and the first array that differs (or saying `entry` is empty).
  compiled_function(const model& f, const compiled_signature& signature, compiled_entry entry);

 private:
  int run(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const override;
  void run_rows(std::size_t n, const std::vector<const double*>& in, const std::vector<double*>& out,
                int* status) const override;

  compiled_entry entry_;
};

// The extern "C" metadata entry points of one function (a name is NULL and a
// size -1 out of range) and the entry point's name, as
// PKMDYN_C_METADATA(pkmdyn_<mechanism>_<function>) gives them.
struct c_metadata {
  int (*n_in)();
  const char* (*name_in)(int);
  int (*size_in)(int);
  int (*n_out)();
  const char* (*name_out)(int);
  int (*size_out)(int);
  const char* entry = nullptr;
};
#define PKMDYN_C_METADATA(entry)                                                                       \
  ::pkmdyn::api::c_metadata {                                                                          \
    &entry##_n_in, &entry##_name_in, &entry##_size_in, &entry##_n_out, &entry##_name_out,              \
        &entry##_size_out, #entry                                                                      \
  }
// compile() of a C entry point with its own metadata, so the two cannot be another function's.
#define PKMDYN_COMPILE_C(model, entry) ::pkmdyn::api::compile(model, &entry, PKMDYN_C_METADATA(entry))
// compile() of a C++ entry point (namespace ns, e.g. pkmdyn::mepam::fixed) with its signature and name.
#define PKMDYN_COMPILE_CPP(model, ns, function) \
  ::pkmdyn::api::compile<ns::function##_signature>(model, &ns::function<double>, #function)

// The signature that C metadata entry points declare.
compiled_signature signature_of(const c_metadata& meta);

namespace detail {

template <class P>
constexpr bool is_input = std::is_same_v<P, const double*>;
template <class P>
constexpr bool is_array = std::is_same_v<P, const double*> || std::is_same_v<P, double*>;

// Generated functions take their inputs (const double*) first, then their outputs (double*).
template <class... A, std::size_t... I>
constexpr bool inputs_first(std::index_sequence<I...>) {
  constexpr std::size_t n = (std::size_t{0} + ... + (is_input<A> ? 1 : 0));
  return ((is_input<A> == (I < n)) && ...);
}

template <class P, std::size_t I, std::size_t N>
P array_argument(const double* const* in, double* const* out) {
  if constexpr (is_input<P>)
    return in[I];
  else
    return out[I - N];
}

template <class... A, std::size_t... I>
compiled_entry entry_of(int (*fn)(A...), std::index_sequence<I...>) {
  static_assert((is_array<A> && ...), "a compiled function takes const double* inputs and double* outputs");
  static_assert(inputs_first<A...>(std::index_sequence<I...>{}), "a compiled function takes its inputs first");
  constexpr std::size_t n = (std::size_t{0} + ... + (is_input<A> ? 1 : 0));
  return [fn](const double* const* in, double* const* out) { return fn(array_argument<A, I, n>(in, out)...); };
}

template <class... A>
constexpr std::size_t input_arrays = (std::size_t{0} + ... + (is_input<A> ? 1 : 0));

// The counts of the entry point's parameters against its metadata's.
void check_arity(const std::string& function, std::size_t inputs, std::size_t outputs,
                 const compiled_signature& signature);

}  // namespace detail

// From the C++ entry point (e.g. &pkmdyn::mepam::fixed::regressor_base<double>)
// and its constexpr <function>_signature (the parameter counts are checked
// against it when this compiles); `entry`, the function's name, is checked when given.
template <class Signature, class... A>
compiled_function compile(const model& f, int (*fn)(A...), const char* entry = nullptr) {
  static_assert(detail::input_arrays<A...> == static_cast<std::size_t>(Signature::n_in) &&
                    sizeof...(A) == static_cast<std::size_t>(Signature::n_in + Signature::n_out),
                "the entry point's parameters disagree with its signature");
  compiled_signature s;
  for (int i = 0; i < Signature::n_in; ++i) {
    s.name_in.emplace_back(Signature::name_in[i]);
    s.size_in.push_back(Signature::size_in[i]);
  }
  for (int i = 0; i < Signature::n_out; ++i) {
    s.name_out.emplace_back(Signature::name_out[i]);
    s.size_out.push_back(Signature::size_out[i]);
  }
  if (entry) s.entry = entry;
  return compiled_function(f, s, detail::entry_of(fn, std::index_sequence_for<A...>{}));
}

// From the extern "C" entry point (e.g. &pkmdyn_mepam_regressor_base) and its
// metadata entry points; signature_mismatch also when the entry point's
// parameter counts disagree with the metadata.
template <class... A>
compiled_function compile(const model& f, int (*fn)(A...), const c_metadata& meta) {
  const compiled_signature s = signature_of(meta);
  detail::check_arity(f.name(), detail::input_arrays<A...>, sizeof...(A) - detail::input_arrays<A...>, s);
  return compiled_function(f, s, detail::entry_of(fn, std::index_sequence_for<A...>{}));
}

}  // namespace pkmdyn::api
