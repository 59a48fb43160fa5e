cmake_minimum_required(VERSION 3.18)
project(pkmdyn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PKMDYN_BUILD_GENERATOR "Build the GiNaC-based generator and the CLI" ON)
option(PKMDYN_BUILD_TESTS "Build the tests" ON)
option(PKMDYN_BUILD_BENCH "Build pkmdyn_bench (Google Benchmark)" ON)
option(PKMDYN_BUILD_PYTHON "Build the Python module (pybind11)" ON)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings for the project's own targets, linked privately (no directory-wide flags).
add_library(pkmdyn_warnings INTERFACE)
target_compile_options(pkmdyn_warnings INTERFACE -Wall -Wextra)
include(cmake/sanitizers.cmake)  # PKMDYN_SANITIZE, pkmdyn_sanitize(<target>)
include(cmake/libmvec.cmake)     # PKMDYN_HAVE_AVX2_LIBMVEC

# Numeric mechanism description and trajectory, beneath generator and runtime.
add_library(pkmdyn_common INTERFACE)
add_library(pkmdyn::common ALIAS pkmdyn_common)
target_include_directories(pkmdyn_common INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

include(cmake/generated.cmake)  # generated_<mechanism>, generated_<mechanism>_c
add_subdirectory(legs)
add_subdirectory(runtime)
add_subdirectory(reference)
add_subdirectory(io)
add_subdirectory(identification)
if(PKMDYN_BUILD_GENERATOR)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
  find_package(yaml-cpp REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(fmt REQUIRED)
  add_subdirectory(generator)
  add_subdirectory(api)
  add_subdirectory(tools)
endif()

if(PKMDYN_BUILD_TESTS AND PKMDYN_BUILD_GENERATOR)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PKMDYN_BUILD_PYTHON AND PKMDYN_BUILD_GENERATOR)
  # Debian's python3, not one earlier on PATH (pyenv): the module is for it.
  if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found (tools/setup installs pybind11-dev): no Python module")
  endif()
endif()
if(PKMDYN_BUILD_BENCH AND PKMDYN_BUILD_GENERATOR)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Installation: the Eigen-only runtime, the generated code and its library, the
# CLI (tools/), the MEPaM config, a CMake package (pkmdyn::runtime,
# pkmdyn::generated_mepam) and pkmdyn.pc. tests/packaging/ builds against it.
set_target_properties(pkmdyn_common PROPERTIES EXPORT_NAME common)
set_target_properties(pkmdyn_warnings PROPERTIES EXPORT_NAME warnings)  # LINK_ONLY of the static runtime
install(TARGETS pkmdyn_common pkmdyn_warnings EXPORT pkmdynTargets)
install(DIRECTORY common/include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES configs/mepam.yaml configs/gough-stewart.yaml configs/hexa.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/pkmdyn/configs)
install(FILES configs/trajectories/gough-stewart.yaml configs/trajectories/hexa.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/pkmdyn/configs/trajectories)
include(CMakePackageConfigHelpers)
set(PKMDYN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pkmdyn)
install(EXPORT pkmdynTargets NAMESPACE pkmdyn:: DESTINATION ${PKMDYN_INSTALL_CMAKEDIR})
if(PKMDYN_BUILD_GENERATOR)
  install(EXPORT pkmdynApiTargets NAMESPACE pkmdyn:: DESTINATION ${PKMDYN_INSTALL_CMAKEDIR})
endif()
configure_package_config_file(cmake/pkmdynConfig.cmake.in ${PROJECT_BINARY_DIR}/pkmdynConfig.cmake
                              INSTALL_DESTINATION ${PKMDYN_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pkmdynConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pkmdynConfig.cmake ${PROJECT_BINARY_DIR}/pkmdynConfigVersion.cmake
        DESTINATION ${PKMDYN_INSTALL_CMAKEDIR})
# pkmdyn.pc finds its prefix from its own location, so `cmake --install --prefix` relocates it.
file(RELATIVE_PATH PKMDYN_PC_TO_PREFIX ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" PKMDYN_PC_TO_PREFIX "${PKMDYN_PC_TO_PREFIX}")
configure_file(cmake/pkmdyn.pc.in ${PROJECT_BINARY_DIR}/pkmdyn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pkmdyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
