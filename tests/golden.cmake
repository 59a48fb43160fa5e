# The golden test of generated/ (interfaces.md section 4): generated/ always
# equals what `pkmdyn generate` writes for configs/mepam.yaml.
#   cmake -DPKMDYN=<pkmdyn binary> -DSRC=<project root> -DOUT=<scratch dir> -P golden.cmake
# Regenerates into OUT (emptied first; and into OUT.again, to tell a
# nondeterministic generator apart) and fails on any file that differs, or that
# is present on one side only.
cmake_minimum_required(VERSION 3.18)

foreach(var PKMDYN SRC OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "golden.cmake: -D${var}=... is required")
  endif()
endforeach()

set(golden ${SRC}/generated)
set(refresh "to refresh generated/ (after reviewing the change), from the project root run:\n    build/bin/pkmdyn generate --out generated")

# Generates twice: once into OUT (the files compared), once into OUT.again, so
# that a generator whose output changes from run to run is told apart from a
# stale generated/.
foreach(dir ${OUT} ${OUT}.again)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  execute_process(
    COMMAND ${PKMDYN} generate --config ${SRC}/configs/mepam.yaml --out ${dir}
    WORKING_DIRECTORY ${SRC}
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "golden: `pkmdyn generate` failed (${rc}):\n${out}${err}")
  endif()
endforeach()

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

set(unstable "")
foreach(f IN LISTS generated_files)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${f} ${OUT}.again/${f} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    list(APPEND unstable ${f})
  endif()
endforeach()
if(unstable)
  string(REPLACE ";" ", " unstable "${unstable}")
  string(APPEND problems "  pkmdyn generate is not deterministic: two runs wrote different ${unstable} "
                         "(compare ${OUT} and ${OUT}.again); generated/ cannot be kept equal to it\n")
endif()

list(LENGTH golden_files n_golden)
if(n_golden EQUAL 0)
  string(APPEND problems "  generated/ is empty\n")
endif()

if(NOT problems STREQUAL "")
  # Plain message() prints verbatim (FATAL_ERROR would re-wrap the diff).
  message("golden: generated/ is not what `pkmdyn generate` writes for configs/mepam.yaml:\n${problems}")
  if(unstable)
    message(FATAL_ERROR "golden: `pkmdyn generate` writes different files from run to run (a generator bug: "
                        "refreshing generated/ will not fix this test); otherwise ${refresh}")
  endif()
  message(FATAL_ERROR "golden: generated/ is out of date; ${refresh}")
endif()
message(STATUS "golden: generated/ matches `pkmdyn generate` (${n_golden} files)")
