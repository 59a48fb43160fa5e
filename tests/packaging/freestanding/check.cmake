# The CTest generated_freestanding: the firmware claim of generated/ ("plain C++17
# with <cmath> only: no heap, no exceptions, no globals"). Each generated .cpp is
# compiled on its own with freestanding flags and NO include path at all: its one
# project include, "mepam_*.hpp", is found next to it, and that header includes
# <cmath> only. The object's undefined symbols must then be libm functions only
# (no operator new, no __cxa_* exception or RTTI support, no std:: symbols).
#   cmake -DCXX=<C++ compiler> -DNM=<nm> -DSRC=<project root> -DOUT=<scratch dir> -P check.cmake
#
# -ffreestanding (__STDC_HOSTED__ = 0, implies -fno-builtin) does not break <cmath>
# with Debian's GCC 12: which headers libstdc++ offers is fixed when it is
# configured (_GLIBCXX_HOSTED), so <cmath> still works and still wraps the C
# library's <math.h>, as it does on a firmware toolchain (newlib, picolibc).
# The flags below are therefore the whole claim, with no fallback needed.
cmake_minimum_required(VERSION 3.18)

foreach(var CXX NM SRC OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(GLOB sources ${SRC}/generated/*.cpp)
if(NOT sources)
  message(FATAL_ERROR "no generated/*.cpp")
endif()

# libm, float and double (GCC may fuse sin and cos into sincos).
set(allowed "^(a?sin|a?cos|a?tan|atan2|sincos|sqrt|cbrt|hypot|exp|log|pow|fabs|fmod)f?$")

foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  # Only the directory of the source itself may provide headers besides <cmath>.
  file(STRINGS ${source} includes REGEX "^[ \t]*#[ \t]*include")
  file(GLOB headers ${SRC}/generated/${name}.hpp)
  foreach(h ${headers})
    file(STRINGS ${h} more REGEX "^[ \t]*#[ \t]*include")
    list(APPEND includes ${more})
  endforeach()
  foreach(line ${includes})
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*(<cmath>|\"mepam_[a-z]+\\.hpp\")")
      message(FATAL_ERROR "${name}: unexpected include: ${line}")
    endif()
  endforeach()

  set(object ${OUT}/${name}.o)
  execute_process(
    COMMAND ${CXX} -std=c++17 -ffreestanding -fno-exceptions -fno-rtti -O1 -c ${source} -o ${object}
    WORKING_DIRECTORY ${OUT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}.cpp does not compile freestanding:\n${out}${err}")
  endif()
  execute_process(COMMAND ${NM} -u ${object} RESULT_VARIABLE rc OUTPUT_VARIABLE symbols ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -u ${object} failed: ${err}")
  endif()
  string(REGEX REPLACE "[ \t]*U[ \t]+" "" symbols "${symbols}")
  string(REGEX REPLACE "\n$" "" symbols "${symbols}")
  string(REPLACE "\n" ";" symbols "${symbols}")
  set(bad)
  foreach(s ${symbols})
    if(NOT s MATCHES "${allowed}")
      list(APPEND bad ${s})
    endif()
  endforeach()
  if(bad)
    message(FATAL_ERROR "${name}.o needs more than libm: ${bad}")
  endif()
  message(STATUS "${name}.cpp: compiles freestanding; undefined symbols: ${symbols}")
endforeach()
