# The golden test of generated/ (interfaces.md section 4): each folder
# generated/<mechanism> equals what `pkmdyn generate` writes for its config.
#   cmake -DPKMDYN=<pkmdyn binary> -DSRC=<project root> -DOUT=<scratch dir>
#         -DCASES=<config>=<folder>[;...] -P golden.cmake
# Regenerates each config into OUT/<folder> (emptied first; and into
# OUT/<folder>.again, to tell a nondeterministic generator apart) and fails on
# any file that differs, or that is present on one side only, and on a folder
# of generated/ that no case covers.
cmake_minimum_required(VERSION 3.18)

foreach(var PKMDYN SRC OUT CASES)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "golden.cmake: -D${var}=... is required")
  endif()
endforeach()

set(n_total 0)
set(problems "")
set(refresh "to refresh generated/ (after reviewing the change), from the project root run:")
set(covered "")
find_program(DIFF_PROGRAM diff)
foreach(case IN LISTS CASES)
  string(REPLACE "=" ";" pair "${case}")
  list(GET pair 0 config)
  list(GET pair 1 folder)
  list(APPEND covered ${folder})
  string(APPEND refresh "\n    build/bin/pkmdyn generate --config ${config} --out generated/${folder}")
  set(golden ${SRC}/generated/${folder})
  set(out ${OUT}/${folder})
  foreach(dir ${out} ${out}.again)
    file(REMOVE_RECURSE ${dir})
    file(MAKE_DIRECTORY ${dir})
    execute_process(
      COMMAND ${PKMDYN} generate --config ${SRC}/${config} --out ${dir}
      WORKING_DIRECTORY ${SRC}
      RESULT_VARIABLE rc
      OUTPUT_VARIABLE log
      ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "golden: `pkmdyn generate --config ${config}` failed (${rc}):\n${log}${err}")
    endif()
  endforeach()

  file(GLOB_RECURSE generated_files RELATIVE ${out} ${out}/*)
  file(GLOB_RECURSE golden_files RELATIVE ${golden} ${golden}/*)
  list(SORT generated_files)
  list(SORT golden_files)
  foreach(f IN LISTS generated_files)
    if(NOT f IN_LIST golden_files)
      string(APPEND problems "  ${folder}/${f}: written by pkmdyn generate, missing from generated/\n")
    endif()
  endforeach()
  foreach(f IN LISTS golden_files)
    if(NOT f IN_LIST generated_files)
      string(APPEND problems "  ${folder}/${f}: in generated/, not written by pkmdyn generate\n")
      continue()
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${golden}/${f} ${out}/${f} RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      string(APPEND problems "  ${folder}/${f}: differs from what pkmdyn generate writes\n")
      if(DIFF_PROGRAM)
        execute_process(COMMAND ${DIFF_PROGRAM} -u ${golden}/${f} ${out}/${f} OUTPUT_VARIABLE d ERROR_QUIET)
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
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out}/${f} ${out}.again/${f} RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      list(APPEND unstable ${folder}/${f})
    endif()
  endforeach()
  if(unstable)
    string(REPLACE ";" ", " unstable "${unstable}")
    string(APPEND problems "  pkmdyn generate is not deterministic: two runs wrote different ${unstable} "
                           "(compare ${out} and ${out}.again); generated/ cannot be kept equal to it\n")
    set(any_unstable TRUE)
  endif()

  list(LENGTH golden_files n_golden)
  if(n_golden EQUAL 0)
    string(APPEND problems "  generated/${folder} is empty\n")
  endif()
  math(EXPR n_total "${n_total} + ${n_golden}")
endforeach()

file(GLOB entries LIST_DIRECTORIES true RELATIVE ${SRC}/generated ${SRC}/generated/*)
foreach(e IN LISTS entries)
  if(NOT e IN_LIST covered)
    string(APPEND problems "  generated/${e}: no config of the golden test writes it (tests/CMakeLists.txt, golden_cases)\n")
  endif()
endforeach()

if(NOT problems STREQUAL "")
  # Plain message() prints verbatim (FATAL_ERROR would re-wrap the diff).
  message("golden: generated/ is not what `pkmdyn generate` writes:\n${problems}")
  if(any_unstable)
    message(FATAL_ERROR "golden: `pkmdyn generate` writes different files from run to run (a generator bug: "
                        "refreshing generated/ will not fix this test); otherwise ${refresh}")
  endif()
  message(FATAL_ERROR "golden: generated/ is out of date; ${refresh}")
endif()
message(STATUS "golden: generated/ matches `pkmdyn generate` (${n_total} files)")
