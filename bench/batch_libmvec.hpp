// The SoA batch of pipeline_ki_base on lanes<double, 4, libmvec_avx2>, built
// in its own AVX2 translation unit (batch_libmvec.cpp) when the configuring
// machine runs AVX2 and links libmvec (PKMDYN_BENCH_LIBMVEC).
#pragma once

#include <cstddef>

namespace pkmdyn::bench {

// Columns as pkmdyn::simd::pipeline_signature lays them out (30 in, 21 out).
std::size_t pipeline_ki_base_batch_libmvec(std::size_t n, const double* const* in, double* const* out, int* status);

}  // namespace pkmdyn::bench
