# The CTest test `fuzz` (label fuzz): configures and builds tests/fuzz with
# clang++ and libFuzzer, replays tests/fuzz/regressions/<target>/, then fuzzes
# each target for TIME seconds from a copy of tests/fuzz/corpus/<target>/.
# Fails on any crash, timeout, leak or sanitizer report; skips (prints
# PKMDYN_FUZZ_SKIP, exit code 77 on CMake >= 3.29) without clang++ or libFuzzer.
#   cmake -DSRC=<project root> -DOUT=<work dir> [-DTIME=20] [-DCXX=clang++] [-DJOBS=2] -P run_fuzz.cmake
cmake_minimum_required(VERSION 3.18)

foreach(var SRC OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_fuzz.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED TIME)
  set(TIME 20)
endif()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()
set(targets fuzz_config fuzz_trajectory fuzz_expression)
set(dict_fuzz_config yaml.dict)
set(dict_fuzz_trajectory yaml.dict)
set(dict_fuzz_expression expression.dict)
set(fuzz_src ${SRC}/tests/fuzz)

function(skip why)
  message(STATUS "PKMDYN_FUZZ_SKIP: ${why}")
  if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.29)
    cmake_language(EXIT 77)
  endif()
  message(FATAL_ERROR "PKMDYN_FUZZ_SKIP: ${why}")
endfunction()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
endfunction()

# 1. clang++ with libFuzzer and the sanitizers.
if(NOT DEFINED CXX OR CXX STREQUAL "")
  find_program(CXX NAMES clang++ clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
endif()
if(NOT CXX)
  skip("no clang++ found")
endif()
file(MAKE_DIRECTORY ${OUT}/probe)
file(WRITE ${OUT}/probe/probe.cpp
     "#include <cstddef>\n#include <cstdint>\n"
     "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
execute_process(COMMAND ${CXX} -fsanitize=fuzzer,address,undefined ${OUT}/probe/probe.cpp -o ${OUT}/probe/probe
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  skip("${CXX} cannot link -fsanitize=fuzzer,address,undefined (libFuzzer missing?):\n${out}")
endif()

# 2. Configure and build the fuzz targets.
set(build ${OUT}/build)
run("configure tests/fuzz" ${CMAKE_COMMAND} -S ${fuzz_src} -B ${build} -DCMAKE_CXX_COMPILER=${CXX}
    -DCMAKE_BUILD_TYPE=RelWithDebInfo)
run("build tests/fuzz" ${CMAKE_COMMAND} --build ${build} --parallel ${JOBS})

# 3. Replay the regressions, then fuzz each target.
set(env ${CMAKE_COMMAND} -E env
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0"
    "LSAN_OPTIONS=suppressions=${fuzz_src}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
set(summary "")
foreach(target ${targets})
  set(work ${OUT}/work/${target})
  file(REMOVE_RECURSE ${work})
  file(MAKE_DIRECTORY ${work}/corpus)
  file(GLOB regressions ${fuzz_src}/regressions/${target}/*)
  if(regressions)
    run("${target}: replaying ${fuzz_src}/regressions/${target}"
        ${env} ${build}/${target} -timeout=10 -rss_limit_mb=4096 ${regressions})
  endif()
  file(GLOB seeds ${fuzz_src}/corpus/${target}/*)
  file(COPY ${seeds} DESTINATION ${work}/corpus)
  # A fixed seed: the CTest run walks the same inputs each time (up to where the
  # time runs out), so a finding there reproduces; longer runs by hand vary it.
  execute_process(COMMAND ${env} ${build}/${target} -seed=1 -max_total_time=${TIME} -timeout=10 -rss_limit_mb=4096
                          -dict=${fuzz_src}/${dict_${target}} -print_final_stats=1 -artifact_prefix=${work}/
                          ${work}/corpus
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  file(WRITE ${work}/log.txt "${out}")
  string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${out}")
  string(REGEX REPLACE ".*: *" "" runs "${runs}")
  string(REGEX MATCH "#[0-9]+[\t ]+DONE[^\n]*" done "${out}")
  if(NOT rc EQUAL 0)
    file(GLOB artifacts ${work}/crash-* ${work}/timeout-* ${work}/leak-* ${work}/oom-* ${work}/slow-unit-*)
    string(LENGTH "${out}" n)
    if(n GREATER 6000)
      math(EXPR start "${n} - 6000")
      string(SUBSTRING "${out}" ${start} 6000 out)
    endif()
    message(FATAL_ERROR "${target} failed (${rc}) after ${runs} executions; input kept: ${artifacts}\n"
                        "log: ${work}/log.txt\n...${out}")
  endif()
  message(STATUS "${target}: ${runs} executions in ${TIME} s (${done})")
  string(APPEND summary "${target}=${runs} ")
endforeach()
message(STATUS "fuzz: clean; executions: ${summary}")
