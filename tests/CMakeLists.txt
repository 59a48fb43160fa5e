# One Catch2 executable per unit: tests/<unit>_test.cpp.
find_package(Catch2 2 REQUIRED)
add_library(pkmdyn_catch_main OBJECT catch_main.cpp)
target_link_libraries(pkmdyn_catch_main PUBLIC Catch2::Catch2)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Built with AVX2 flags, and only where the machine runs them (below).
list(FILTER test_sources EXCLUDE REGEX "lanes_libmvec_test\\.cpp$")
if(PKMDYN_HAVE_AVX2_LIBMVEC AND TARGET generated_mepam)
  list(APPEND test_sources ${CMAKE_CURRENT_SOURCE_DIR}/lanes_libmvec_test.cpp)
  set_source_files_properties(lanes_libmvec_test.cpp PROPERTIES COMPILE_OPTIONS "${PKMDYN_AVX2_LIBMVEC_FLAGS}")
endif()
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE pkmdyn_catch_main pkmdyn_api generator runtime pkmdyn_warnings)
  if(TARGET reference)
    target_link_libraries(${name} PRIVATE reference)
  endif()
  if(TARGET generated_mepam)
    target_link_libraries(${name} PRIVATE generated_mepam)
  endif()
  if(TARGET generated_mepam_c AND name MATCHES "^(generated_code|precision_thresholds)_test$")
    target_link_libraries(${name} PRIVATE generated_mepam_c)
  endif()
  target_compile_definitions(${name} PRIVATE
    PKMDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PKMDYN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
if(TARGET lanes_libmvec_test)
  target_link_libraries(lanes_libmvec_test PRIVATE mvec)
endif()

# generated/<folder> equals what `pkmdyn generate` writes for its config (tests/golden.cmake).
set(golden_cases "configs/mepam.yaml=mepam;configs/gough-stewart.yaml=gough_stewart;configs/hexa.yaml=hexa")
add_test(NAME generated_golden COMMAND ${CMAKE_COMMAND} -DPKMDYN=$<TARGET_FILE:pkmdyn> -DSRC=${PROJECT_SOURCE_DIR}
                                       -DOUT=${PROJECT_BINARY_DIR}/golden "-DCASES=${golden_cases}"
                                       -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)

# The operation counts may only fall (docs/opcounts-baseline.json).
add_test(NAME opcounts_baseline
         COMMAND ${CMAKE_COMMAND} -DPKMDYN=$<TARGET_FILE:pkmdyn> -DBASELINE=${PROJECT_SOURCE_DIR}/docs/opcounts-baseline.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/opcounts_baseline.cmake)

# pkmdyn export-mjcf writes the MuJoCo model (tests/export_mjcf_test.cpp checks its content).
add_test(NAME export_mjcf_cli COMMAND pkmdyn export-mjcf --out ${PROJECT_BINARY_DIR}/mepam.xml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
if(TARGET export_mjcf_test)
  add_dependencies(export_mjcf_test pkmdyn)  # it runs the binary
endif()
foreach(runs_binary cli_test shipped_configs_test)
  if(TARGET ${runs_binary})
    add_dependencies(${runs_binary} pkmdyn)  # it runs the binary
  endif()
endforeach()

# Packaging: the installed tree serves a find_package / pkg-config consumer
# (tests/packaging/consumer), and the generated code compiles freestanding.
add_test(NAME packaging_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
                 -DPREFIX=${PROJECT_BINARY_DIR}/install-test -DCXX=${CMAKE_CXX_COMPILER} -DCONFIG=$<CONFIG>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/install_and_build.cmake)
add_test(NAME generated_freestanding
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DNM=${CMAKE_NM} -DSRC=${PROJECT_SOURCE_DIR}
                 -DMECHANISMS=mepam -DOUT=${PROJECT_BINARY_DIR}/freestanding -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/freestanding/check.cmake)
set_tests_properties(packaging_consumer generated_freestanding PROPERTIES LABELS packaging TIMEOUT 900)


# --- fuzz (issue 7): libFuzzer targets for the config loader, the trajectory
# loader and the expression parser (tests/fuzz/, docs/robustness.md). Builds
# tests/fuzz with clang++ into the build tree, replays tests/fuzz/regressions,
# fuzzes each target 20 s; skipped without clang++ or libFuzzer. `ctest -L fuzz`.
add_test(NAME fuzz
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/fuzz -DTIME=20
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
set_tests_properties(fuzz PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "PKMDYN_FUZZ_SKIP")
# --- end fuzz

# The CLI examples of README.md and docs/*.md run and exit 0 (tests/docs_examples.cmake).
add_test(NAME docs_examples COMMAND ${CMAKE_COMMAND} -DPKMDYN=$<TARGET_FILE:pkmdyn> -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/docs_examples -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples.cmake)

# The C99 output on a Cortex-M4F image and under qemu-arm along trajectory A
# (tests/firmware/check.cmake, docs/firmware.md). `ctest -L firmware`.
add_executable(firmware_trajectory_states firmware/trajectory_states.cpp)
target_link_libraries(firmware_trajectory_states PRIVATE pkmdyn::common pkmdyn_warnings)
# stack_depth.py (the image's worst stack) needs a Python 3 interpreter; Debian's, as for the module.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found (tools/setup installs it): the test firmware will fail")
endif()
add_test(NAME firmware
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/firmware
                 -DHOST_CC=${CMAKE_C_COMPILER} -DSTATES=$<TARGET_FILE:firmware_trajectory_states>
                 -DPYTHON3=${Python3_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check.cmake)
set_tests_properties(firmware PROPERTIES LABELS firmware TIMEOUT 1800)
