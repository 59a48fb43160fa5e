# PKMDYN_HAVE_AVX2_LIBMVEC: the configuring machine runs AVX2 code and links
# glibc's vector math library (libmvec), so a translation unit built with
# PKMDYN_AVX2_LIBMVEC_FLAGS may use lanes<double, 4, libmvec_avx2>
# (runtime/include/pkmdyn/lanes_libmvec.hpp). Used by the benchmark and its test.
include(CheckCXXSourceRuns)
include(CMakePushCheckState)
set(PKMDYN_AVX2_LIBMVEC_FLAGS -mavx2 -fno-math-errno)
cmake_push_check_state(RESET)
set(CMAKE_REQUIRED_FLAGS "-mavx2")
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_runs([=[
#include <immintrin.h>
extern "C" __m256d _ZGVdN4v_sin(__m256d);
int main() {
  if (!__builtin_cpu_supports("avx2")) return 1;
  double r[4];
  _mm256_storeu_pd(r, _ZGVdN4v_sin(_mm256_set1_pd(0.5)));
  return r[0] > 0.47 && r[0] < 0.48 ? 0 : 1;
}]=] PKMDYN_HAVE_AVX2_LIBMVEC)
cmake_pop_check_state()
