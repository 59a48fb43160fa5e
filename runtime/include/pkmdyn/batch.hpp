// pkmdyn::simd::evaluate_batch: one generated function (generated/mepam_*.hpp)
// over n samples laid out as structure of arrays, N samples a call through
// lanes<S, N> (pkmdyn/lanes.hpp), the last n % N one by one. Header-only, no
// heap, no Eigen, no GiNaC.
//
// Layout: a function's array arguments are flattened into columns, in
// argument order: for the fused pipelines (R[9], p[3], v[3], omega[3],
// vdot[3], omegadot[3], wrench[6] -> q[9], lambda[6], tau[6]) in[0..8] are
// the columns of R, in[9..11] those of p, ..., in[24..29] those of wrench;
// out[0..8] are q, out[9..14] lambda, out[15..20] tau. Column c holds n values:
// in[c][i] is component c of sample i.
//
// Statuses: status[i] is what the scalar function returns for sample i. A block
// of N samples whose lanes call fails (some lane failed a guard, lanes.hpp) is
// evaluated again sample by sample with the scalar instantiation, so each
// sample gets its own status and every valid sample its outputs. As with the
// scalar functions, a failed sample's outputs are left untouched.
//
// The function is passed as a callable that accepts the argument pointers for
// any scalar type, e.g.
//   auto f = [](auto... a) { return pkmdyn::mepam::fixed::pipeline_ki_base(a...); };
// (the generated signatures take const T* inputs and T* outputs, so the call
// deduces T: f is instantiated for S and for lanes<S, N> only).
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "pkmdyn/lanes.hpp"

namespace pkmdyn::simd {

// The sizes of a function's array arguments, in order.
template <int... sizes>
struct arguments {
  static constexpr std::size_t count = sizeof...(sizes);
  static constexpr int columns = (0 + ... + sizes);
  // Column at which each argument starts.
  static constexpr std::array<int, sizeof...(sizes)> offsets() {
    std::array<int, sizeof...(sizes)> r{};
    const int s[] = {sizes..., 0};  // the trailing 0 keeps the array non-empty
    int at = 0;
    for (std::size_t a = 0; a < sizeof...(sizes); ++a) {
      r[a] = at;
      at += s[a];
    }
    return r;
  }
};

template <class In, class Out>
struct signature {};

// pipeline_{ki,noc}_{full,base}: R, p, v, omega, vdot, omegadot, wrench -> q, lambda, tau.
using pipeline_signature = signature<arguments<9, 3, 3, 3, 3, 3, 6>, arguments<9, 6, 6>>;

namespace detail {

template <class In, class Out, class F, class T, std::size_t... I, std::size_t... J>
int call(F& f, const T* x, T* y, std::index_sequence<I...>, std::index_sequence<J...>) {
  constexpr auto in_at = In::offsets();
  constexpr auto out_at = Out::offsets();
  return f((x + in_at[I])..., (y + out_at[J])...);
}

// One sample with the scalar instantiation; its outputs stored only on success.
template <class In, class Out, class S, class F>
int evaluate_one(F& f, std::size_t i, const S* const* in, S* const* out) {
  S x[In::columns];
  S y[Out::columns];
  for (int c = 0; c < In::columns; ++c) x[c] = in[c][i];
  const int status = call<In, Out>(f, static_cast<const S*>(x), y, std::make_index_sequence<In::count>{},
                                   std::make_index_sequence<Out::count>{});
  if (status == 0)
    for (int c = 0; c < Out::columns; ++c) out[c][i] = y[c];
  return status;
}

}  // namespace detail

// Evaluates f over samples [0, n): in has In::columns pointers, out
// Out::columns, each to n values; status (n values) receives each sample's
// status. Returns the number of samples whose status is nonzero.
template <class S = double, int N = 4, class M = lane_math<S, N>, class F, int... in_sizes, int... out_sizes>
std::size_t evaluate_batch(F f, signature<arguments<in_sizes...>, arguments<out_sizes...>>, std::size_t n,
                           const S* const* in, S* const* out, int* status) {
  using in_args = arguments<in_sizes...>;
  using out_args = arguments<out_sizes...>;
  using block = lanes<S, N, M>;
  static_assert(in_args::columns > 0 && out_args::columns > 0, "a generated function has inputs and outputs");
  constexpr auto nin = std::make_index_sequence<in_args::count>{};
  constexpr auto nout = std::make_index_sequence<out_args::count>{};
  std::size_t failed = 0;
  std::size_t i = 0;
  for (; i + N <= n; i += N) {
    block x[in_args::columns];
    block y[out_args::columns];
    for (int c = 0; c < in_args::columns; ++c)
      for (int k = 0; k < N; ++k) x[c].v[k] = in[c][i + k];
    if (detail::call<in_args, out_args>(f, static_cast<const block*>(x), y, nin, nout) == 0) {
      for (int c = 0; c < out_args::columns; ++c)
        for (int k = 0; k < N; ++k) out[c][i + k] = y[c].v[k];
      for (int k = 0; k < N; ++k) status[i + k] = 0;
      continue;
    }
    // Some lane failed: only the scalar function says which, and fills the rest.
    for (int k = 0; k < N; ++k) {
      status[i + k] = detail::evaluate_one<in_args, out_args>(f, i + k, in, out);
      failed += status[i + k] != 0;
    }
  }
  for (; i < n; ++i) {
    status[i] = detail::evaluate_one<in_args, out_args>(f, i, in, out);
    failed += status[i] != 0;
  }
  return failed;
}

}  // namespace pkmdyn::simd
