# The CTest packaging_consumer: installs the build tree into a fresh prefix, then
# builds tests/packaging/consumer against it with find_package(pkmdyn) and runs it,
# and compiles the same consumer once more from `pkg-config --cflags --libs pkmdyn`.
#   cmake -DBUILD=<pkmdyn build dir> -DSRC=<project root> -DPREFIX=<install prefix>
#         -DCXX=<C++ compiler> [-DCONFIG=<build config>] -P install_and_build.cmake
cmake_minimum_required(VERSION 3.18)

foreach(var BUILD SRC PREFIX CXX)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_and_build.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(LENGTH "${out}" n)
  if(n GREATER 4000)
    string(SUBSTRING "${out}" 0 4000 out)
    set(out "${out}\n[... ${n} characters in all]\n")
  endif()
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}): ${ARGN}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${PREFIX})
set(config_args)
if(DEFINED CONFIG AND NOT CONFIG STREQUAL "")
  set(config_args --config ${CONFIG})
endif()
run("install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} ${config_args})

# What must be in place. The libdir may be lib or lib/<multiarch>: find it.
file(GLOB_RECURSE pc_files ${PREFIX}/*/pkmdyn.pc)
file(GLOB_RECURSE config_files ${PREFIX}/*/pkmdynConfig.cmake)
if(NOT pc_files OR NOT config_files)
  message(FATAL_ERROR "no pkmdyn.pc or pkmdynConfig.cmake under ${PREFIX}")
endif()
list(GET pc_files 0 pc_file)
get_filename_component(pc_dir ${pc_file} DIRECTORY)
foreach(f bin/pkmdyn
          include/pkmdyn/kinematics.hpp include/pkmdyn/description.hpp include/pkmdyn/state.hpp
          include/pkmdyn/errors.hpp include/pkmdyn/trajectory.hpp
          include/pkmdyn/generated/mepam/mepam_fixed.hpp include/pkmdyn/generated/mepam/mepam_fixed_capi.h
          include/pkmdyn/generated/mepam/fixed/pipeline_ki_full.hpp include/pkmdyn/generated/mepam/fixed/pipeline_ki_full.cpp
          include/pkmdyn/generated/mepam/mepam_inertia.hpp include/pkmdyn/generated/mepam/mepam_geometry.hpp
          include/pkmdyn/generated/mepam/c/mepam_fixed.h include/pkmdyn/generated/mepam/c/mepam_fixed_pipeline_ki_base.c
          share/pkmdyn/configs/mepam.yaml share/pkmdyn/configs/gough-stewart.yaml
          share/pkmdyn/configs/trajectories/gough-stewart.yaml share/pkmdyn/configs/hexa.yaml
          share/pkmdyn/configs/trajectories/hexa.yaml)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${PREFIX}/${f}")
  endif()
endforeach()
foreach(lib pkmdyn_runtime pkmdyn_generated_mepam pkmdyn_generated_mepam_c)
  if(NOT EXISTS ${pc_dir}/../lib${lib}.a)
    message(FATAL_ERROR "not installed: ${pc_dir}/../lib${lib}.a")
  endif()
endforeach()
if(EXISTS ${PREFIX}/include/pkmdyn/reference_mujoco.hpp)
  message(FATAL_ERROR "the MuJoCo reference header is installed, its library is not")
endif()

# The runtime must not pull in the generator's dependencies.
file(GLOB_RECURSE target_files ${PREFIX}/*/pkmdynTargets*.cmake)
foreach(f ${target_files})
  file(READ ${f} text)
  string(TOLOWER "${text}" text)
  foreach(dep ginac cln yaml-cpp fmt mujoco)
    if(text MATCHES "[^a-z_]${dep}[^a-z_]")
      message(FATAL_ERROR "${f} mentions ${dep}: the installed libraries must depend on Eigen only")
    endif()
  endforeach()
endforeach()

# The installed CLI runs and finds its installed config (from a directory outside the sources).
run("installed pkmdyn --help" ${PREFIX}/bin/pkmdyn --help)
run("installed pkmdyn export-mjcf" ${PREFIX}/bin/pkmdyn export-mjcf --config ${PREFIX}/share/pkmdyn/configs/mepam.yaml)
if(NOT last_output MATCHES "<mujoco model=\"mepam\">")
  message(FATAL_ERROR "installed pkmdyn export-mjcf wrote no MJCF")
endif()

# 1. CMake: find_package(pkmdyn) from the installed prefix only.
set(consumer_build ${PREFIX}-consumer)
file(REMOVE_RECURSE ${consumer_build})
run("configure the consumer" ${CMAKE_COMMAND} -S ${SRC}/tests/packaging/consumer -B ${consumer_build}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_BUILD_TYPE=Release)
file(STRINGS ${consumer_build}/CMakeCache.txt found_dir REGEX "^pkmdyn_DIR:")
if(NOT found_dir MATCHES "^pkmdyn_DIR:PATH=${PREFIX}/")
  message(FATAL_ERROR "the consumer found pkmdyn elsewhere than in ${PREFIX}: ${found_dir}")
endif()
run("build the consumer" ${CMAKE_COMMAND} --build ${consumer_build})
run("run the consumer (CMake)" ${consumer_build}/pkmdyn_consumer)

# 2. pkg-config, when it is there.
find_program(PKG_CONFIG_EXECUTABLE NAMES pkg-config pkgconf)
if(PKG_CONFIG_EXECUTABLE)
  set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
  run("pkg-config" ${PKG_CONFIG_EXECUTABLE} --cflags --libs pkmdyn)
  string(STRIP "${last_output}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run("build the consumer (pkg-config)" ${CXX} -std=c++17 -O1 ${SRC}/tests/packaging/consumer/main.cpp ${flags}
      -o ${consumer_build}/pkmdyn_consumer_pc)
  run("run the consumer (pkg-config)" ${consumer_build}/pkmdyn_consumer_pc)
else()
  message(STATUS "pkg-config not found: pkmdyn.pc not exercised")
endif()
