// Compiled with -mavx2 -fno-math-errno (bench/CMakeLists.txt). Only what the
// batch needs is included, so that no inline code built for AVX2 is shared
// with the portable translation units; the scalar fallback is the library's
// instantiation (extern below), not one compiled here.
#include "batch_libmvec.hpp"

#include "mepam_fixed.hpp"
#include "pkmdyn/batch.hpp"
#include "pkmdyn/lanes_libmvec.hpp"

namespace pkmdyn::bench {

std::size_t pipeline_ki_base_batch_libmvec(std::size_t n, const double* const* in, double* const* out, int* status) {
  const auto f = [](auto... a) { return pkmdyn::mepam::fixed::pipeline_ki_base(a...); };
  return simd::evaluate_batch<double, 4, simd::libmvec_avx2>(f, simd::pipeline_signature{}, n, in, out, status);
}

}  // namespace pkmdyn::bench
