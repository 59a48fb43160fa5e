# libFuzzer targets for the input parsers: the mechanism config loader, the
# trajectory loader and the expression parser (docs/robustness.md).
# A standalone project, built with clang++ and -fsanitize=fuzzer,address,undefined;
# it compiles the three generator sources it needs directly, so it does not
# depend on how the main build is configured. The CTest test `fuzz`
# (tests/fuzz/run_fuzz.cmake) configures, builds and runs it.
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz -j2
cmake_minimum_required(VERSION 3.18)
project(pkmdyn_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

get_filename_component(PKMDYN_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

set(PKMDYN_FUZZ_SANITIZE "address,undefined" CACHE STRING "Sanitizers besides fuzzer")
set(sanitize_flags -fsanitize=${PKMDYN_FUZZ_SANITIZE} -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The parsers under test, instrumented for coverage (fuzzer-no-link) and the sanitizers.
add_library(pkmdyn_fuzz_parsers STATIC
  ${PKMDYN_ROOT}/generator/expression.cpp
  ${PKMDYN_ROOT}/generator/mechanism.cpp
  ${PKMDYN_ROOT}/generator/trajectory_loader.cpp)
target_include_directories(pkmdyn_fuzz_parsers PUBLIC
  ${PKMDYN_ROOT}/generator/include ${PKMDYN_ROOT}/common/include ${PKMDYN_ROOT}/legs/include)
target_compile_options(pkmdyn_fuzz_parsers PUBLIC ${sanitize_flags} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(pkmdyn_fuzz_parsers PUBLIC PkgConfig::GINAC yaml-cpp fmt::fmt)

foreach(target fuzz_config fuzz_trajectory fuzz_expression)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${sanitize_flags})
  target_link_libraries(${target} PRIVATE pkmdyn_fuzz_parsers)
endforeach()
