// pkmdyn::simd::libmvec_avx2: the transcendental functions of
// lanes<double, 4, libmvec_avx2> from glibc's vector math library (libmvec,
// glibc 2.35 or later for asin, acos, atan2, tan), four doubles a call. Its
// results are within a few ulp of the scalar functions, not bit for bit as
// with the default policy. Needs an AVX2 build of the including file
// (-mavx2) and -lmvec at link time; check __builtin_cpu_supports("avx2")
// before calling such code on a machine that may lack it.
#pragma once

#if !defined(__AVX2__)
#error "pkmdyn/lanes_libmvec.hpp needs an AVX2 build (-mavx2)"
#endif

#include <immintrin.h>

#include "pkmdyn/lanes.hpp"

extern "C" {
__m256d _ZGVdN4v_sin(__m256d);
__m256d _ZGVdN4v_cos(__m256d);
__m256d _ZGVdN4v_tan(__m256d);
__m256d _ZGVdN4v_asin(__m256d);
__m256d _ZGVdN4v_acos(__m256d);
__m256d _ZGVdN4vv_atan2(__m256d, __m256d);
}

namespace pkmdyn::simd {

struct libmvec_avx2 {
  static void sin(const double* a, double* r) { _mm256_storeu_pd(r, _ZGVdN4v_sin(_mm256_loadu_pd(a))); }
  static void cos(const double* a, double* r) { _mm256_storeu_pd(r, _ZGVdN4v_cos(_mm256_loadu_pd(a))); }
  static void tan(const double* a, double* r) { _mm256_storeu_pd(r, _ZGVdN4v_tan(_mm256_loadu_pd(a))); }
  static void asin(const double* a, double* r) { _mm256_storeu_pd(r, _ZGVdN4v_asin(_mm256_loadu_pd(a))); }
  static void acos(const double* a, double* r) { _mm256_storeu_pd(r, _ZGVdN4v_acos(_mm256_loadu_pd(a))); }
  static void atan2(const double* y, const double* x, double* r) {
    _mm256_storeu_pd(r, _ZGVdN4vv_atan2(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
  }
};

}  // namespace pkmdyn::simd
