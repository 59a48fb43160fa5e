# pkmdyn_bench: per-sample cost of the generated models against the MuJoCo
# reference (Google Benchmark). Built when find_package(benchmark) succeeds.
if(NOT TARGET generated_mepam OR NOT TARGET reference)
  message(STATUS "pkmdyn_bench: needs generated_mepam and the MuJoCo reference; not built")
  return()
endif()

# The Gough-Stewart models: only the two functions timed, compiled from generated/
# (no library of that folder is built by default: cmake/generated.cmake).
set(gough_stewart_dir ${PROJECT_SOURCE_DIR}/generated/gough_stewart/fixed)
add_executable(pkmdyn_bench pkmdyn_bench.cpp mujoco_baseline.hpp gough_stewart_bench.cpp
               ${gough_stewart_dir}/idm_ki_base.cpp ${gough_stewart_dir}/pipeline_ki_base.cpp)
target_include_directories(pkmdyn_bench PRIVATE ${PROJECT_SOURCE_DIR}/generated)
# generator: only for the YAML loader (configs/mepam.yaml), outside the timed loops.
target_link_libraries(pkmdyn_bench PRIVATE generated_mepam reference runtime generator benchmark::benchmark
                      pkmdyn_warnings)
target_compile_definitions(pkmdyn_bench PRIVATE PKMDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The batch on glibc's vector math (cmake/libmvec.cmake): one translation unit
# with its own flags, nothing else built so.
if(PKMDYN_HAVE_AVX2_LIBMVEC)
  target_sources(pkmdyn_bench PRIVATE batch_libmvec.cpp)
  set_source_files_properties(batch_libmvec.cpp PROPERTIES COMPILE_OPTIONS "${PKMDYN_AVX2_LIBMVEC_FLAGS}")
  target_compile_definitions(pkmdyn_bench PRIVATE PKMDYN_BENCH_LIBMVEC)
  target_link_libraries(pkmdyn_bench PRIVATE mvec)
endif()

# Smoke test: the executable runs (not timed).
if(PKMDYN_BUILD_TESTS)
  add_test(NAME pkmdyn_bench_smoke
           COMMAND pkmdyn_bench --benchmark_min_time=0.01 --benchmark_filter=BM_pipeline_ki_full
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
