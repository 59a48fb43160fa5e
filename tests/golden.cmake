# The golden test of generated/ (interfaces.md section 4): generated/ always
# equals what `pkmdyn generate` writes for configs/mepam.yaml.
#   cmake -DPKMDYN=<pkmdyn binary> -DSRC=<project root> -DOUT=<scratch dir> -P golden.cmake
# Regenerates into OUT (emptied first) and fails on any file that differs, or
# that is present on one side only.
cmake_minimum_required(VERSION 3.18)

foreach(var PKMDYN SRC OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "golden.cmake: -D${var}=... is required")
  endif()
endforeach()

set(golden ${SRC}/generated)
set(refresh "to refresh generated/ (after reviewing the change), from the project root run:\n    build/bin/pkmdyn generate --out generated")

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(
  COMMAND ${PKMDYN} generate --config ${SRC}/configs/mepam.yaml --out ${OUT}
  WORKING_DIRECTORY ${SRC}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "golden: `pkmdyn generate` failed (${rc}):\n${out}${err}")
endif()

file(GLOB generated_files RELATIVE ${OUT} ${OUT}/*)
file(GLOB golden_files RELATIVE ${golden} ${golden}/*)
list(SORT generated_files)
list(SORT golden_files)

find_program(DIFF_PROGRAM diff)
set(problems "")
foreach(f IN LISTS generated_files)
  if(NOT f IN_LIST golden_files)
    string(APPEND problems "  ${f}: written by pkmdyn generate, missing from generated/\n")
  endif()
endforeach()
foreach(f IN LISTS golden_files)
  if(NOT f IN_LIST generated_files)
    string(APPEND problems "  ${f}: in generated/, not written by pkmdyn generate\n")
    continue()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${golden}/${f} ${OUT}/${f} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    string(APPEND problems "  ${f}: differs from what pkmdyn generate writes\n")
    if(DIFF_PROGRAM)
      execute_process(COMMAND ${DIFF_PROGRAM} -u ${golden}/${f} ${OUT}/${f} OUTPUT_VARIABLE d ERROR_QUIET)
      string(LENGTH "${d}" n)
      if(n GREATER 3000)
        string(SUBSTRING "${d}" 0 3000 d)
        string(APPEND d "\n    ... (diff cut at 3000 characters)\n")
      endif()
      string(APPEND problems "${d}\n")
    endif()
  endif()
endforeach()

list(LENGTH golden_files n_golden)
if(n_golden EQUAL 0)
  string(APPEND problems "  generated/ is empty\n")
endif()

if(NOT problems STREQUAL "")
  message(FATAL_ERROR "golden: generated/ is not what `pkmdyn generate` writes for configs/mepam.yaml:\n"
                      "${problems}\n${refresh}")
endif()
message(STATUS "golden: generated/ matches `pkmdyn generate` (${n_golden} files)")
