// pkmdyn::simd::lanes<S, N>: N scalars evaluated in lock step, a scalar type
// for the generated templates (generated/mepam_*.hpp) so that one call
// evaluates N samples. Header-only, no Eigen, no heap, no intrinsics: every
// operation is a plain loop of fixed length N, which GCC and Clang vectorise
// at -O2/-O3 with whatever the target offers (SSE2 on a portable x86-64 build).
//
// N = 4 by default: SSE2 holds 2 doubles a register and AVX 4, so 4 lanes
// fill an AVX register when the user builds with -mavx2 and are two
// independent SSE2 operations (more instruction-level parallelism) otherwise.
//
// Guards. A comparison gives a lane_mask; its operator! is true when ANY lane
// fails, so the generated `if (!(a <= b)) return status;` returns the status
// of the first guard some lane fails, and writes no output (as the scalar
// function does). A nonzero status therefore means "some lane failed": it is
// the status of at least one lane, not of each. The caller re-runs those
// samples with the scalar instantiation to learn which (pkmdyn/batch.hpp
// does).
//
// The transcendental functions (sin, cos, atan2, acos, asin, sqrt, tan) call
// std:: lane by lane: results are those of the scalar build, bit for bit
// (sqrt and abs vectorise; the others stay scalar libm calls), unless the
// third parameter names another policy: lanes<double, 4, libmvec_avx2>
// (pkmdyn/lanes_libmvec.hpp) calls glibc's vector math, within a few ulp.
#pragma once

#include <cmath>
#include <cstddef>


namespace pkmdyn::simd {

// The transcendental functions on N lanes, one std:: call a lane: bit for bit
// the scalar build's results. lanes' third parameter can name another such
// policy (pkmdyn/lanes_libmvec.hpp).
template <class S, int N>
struct lane_math {
  static void sin(const S* a, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::sin(a[k]);
  }
  static void cos(const S* a, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::cos(a[k]);
  }
  static void tan(const S* a, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::tan(a[k]);
  }
  static void asin(const S* a, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::asin(a[k]);
  }
  static void acos(const S* a, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::acos(a[k]);
  }
  static void atan2(const S* y, const S* x, S* r) {
    for (int k = 0; k < N; ++k) r[k] = std::atan2(y[k], x[k]);
  }
};


// Per-lane result of a comparison.
template <int N>
struct lane_mask {
  bool ok[N];

  // True when some lane fails: what `if (!(cond)) return status;` needs.
  bool operator!() const {
    bool failed = false;
    for (int k = 0; k < N; ++k) failed |= !ok[k];
    return failed;
  }
  bool all() const {
    bool passed = true;
    for (int k = 0; k < N; ++k) passed &= ok[k];
    return passed;
  }
};

// Alignment of a whole register's worth of lanes when N * sizeof(S) is a power
// of two (vector loads and stores), else that of S.
constexpr std::size_t lanes_alignment(std::size_t bytes, std::size_t fallback) {
  return (bytes & (bytes - 1)) == 0 ? bytes : fallback;
}

template <class S, int N, class M = lane_math<S, N>>
struct alignas(lanes_alignment(sizeof(S) * N, alignof(S))) lanes {
  static_assert(N > 0, "lanes needs at least one lane");
  S v[N];

  lanes() = default;
  // Broadcast: the generated code's constants T(0.137) and mixed scalar operands.
  lanes(S x) {  // NOLINT(google-explicit-constructor): implicit on purpose
    for (int k = 0; k < N; ++k) v[k] = x;
  }

  S& operator[](int k) { return v[k]; }
  const S& operator[](int k) const { return v[k]; }

  // Hidden friends: found by ADL from the generated code's unqualified calls
  // (after its `using std::sin;`), and a scalar operand converts implicitly.
  friend lanes operator+(const lanes& a, const lanes& b) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = a.v[k] + b.v[k];
    return r;
  }
  friend lanes operator-(const lanes& a, const lanes& b) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = a.v[k] - b.v[k];
    return r;
  }
  friend lanes operator*(const lanes& a, const lanes& b) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = a.v[k] * b.v[k];
    return r;
  }
  friend lanes operator/(const lanes& a, const lanes& b) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = a.v[k] / b.v[k];
    return r;
  }
  friend lanes operator-(const lanes& a) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = -a.v[k];
    return r;
  }
  friend lanes operator+(const lanes& a) { return a; }

  lanes& operator+=(const lanes& b) { return *this = *this + b; }
  lanes& operator-=(const lanes& b) { return *this = *this - b; }
  lanes& operator*=(const lanes& b) { return *this = *this * b; }
  lanes& operator/=(const lanes& b) { return *this = *this / b; }

  friend lane_mask<N> operator<(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] < b.v[k];
    return m;
  }
  friend lane_mask<N> operator<=(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] <= b.v[k];
    return m;
  }
  friend lane_mask<N> operator>(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] > b.v[k];
    return m;
  }
  friend lane_mask<N> operator>=(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] >= b.v[k];
    return m;
  }
  friend lane_mask<N> operator==(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] == b.v[k];
    return m;
  }
  friend lane_mask<N> operator!=(const lanes& a, const lanes& b) {
    lane_mask<N> m;
    for (int k = 0; k < N; ++k) m.ok[k] = a.v[k] != b.v[k];
    return m;
  }

  // Every lane of a through one of the policy's functions (lane_math above).
  template <void (*f)(const S*, S*)>
  static lanes through(const lanes& a) {
    lanes r;
    f(a.v, r.v);
    return r;
  }

  // The functions the generated code calls (its `using std::...;` list).
  // isfinite holds when every lane is finite, so one bad lane fails the call,
  // as a failed guard does.
  friend bool isfinite(const lanes& a) {
    bool finite = true;
    for (int k = 0; k < N; ++k) finite = finite && std::isfinite(a.v[k]);
    return finite;
  }
  friend lanes abs(const lanes& a) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = std::abs(a.v[k]);
    return r;
  }
  friend lanes sqrt(const lanes& a) {
    lanes r;
    for (int k = 0; k < N; ++k) r.v[k] = std::sqrt(a.v[k]);
    return r;
  }
  friend lanes sin(const lanes& a) { return through<&M::sin>(a); }
  friend lanes cos(const lanes& a) { return through<&M::cos>(a); }
  friend lanes tan(const lanes& a) { return through<&M::tan>(a); }
  friend lanes asin(const lanes& a) { return through<&M::asin>(a); }
  friend lanes acos(const lanes& a) { return through<&M::acos>(a); }
  friend lanes atan2(const lanes& y, const lanes& x) {
    lanes r;
    M::atan2(y.v, x.v, r.v);
    return r;
  }
};

}  // namespace pkmdyn::simd
