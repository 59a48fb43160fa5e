cmake_minimum_required(VERSION 3.18)
project(pkmdyn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(PKMDYN_BUILD_GENERATOR "Build the GiNaC-based generator and the CLI" ON)
option(PKMDYN_BUILD_TESTS "Build the tests" ON)
option(PKMDYN_BUILD_BENCH "Build pkmdyn_bench (Google Benchmark)" ON)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings for the project's own targets, linked privately (no directory-wide flags).
add_library(pkmdyn_warnings INTERFACE)
target_compile_options(pkmdyn_warnings INTERFACE -Wall -Wextra)

# Numeric mechanism description and trajectory, beneath generator and runtime.
add_library(pkmdyn_common INTERFACE)
add_library(pkmdyn::common ALIAS pkmdyn_common)
target_include_directories(pkmdyn_common INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# generated/ holds only what `pkmdyn generate` writes for configs/mepam.yaml;
# its library is defined here so the directory stays byte-identical to that output.
file(GLOB generated_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.cpp)
if(generated_sources)
  add_library(generated_mepam STATIC ${generated_sources})
  target_include_directories(generated_mepam PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pkmdyn/generated>)
endif()
add_subdirectory(runtime)
if(PKMDYN_BUILD_GENERATOR)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
  find_package(yaml-cpp REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(fmt REQUIRED)
  add_subdirectory(generator)
  add_subdirectory(tools)
endif()

if(PKMDYN_BUILD_TESTS AND PKMDYN_BUILD_GENERATOR)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PKMDYN_BUILD_BENCH AND PKMDYN_BUILD_GENERATOR)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
