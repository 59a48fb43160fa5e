# The CTest generated_freestanding: the firmware claim of generated/ ("plain C++17
# with <cmath> only, C99 with <math.h> only: no heap, no exceptions, no globals"),
# warning-free. Each generated source (the C++ backend's <mode>/<function>.cpp,
# double and float instantiations; the C99 backend's c/*.c, _d and _f) is
# compiled on its own with freestanding flags, -Werror under -Wall -Wextra
# -Wconversion -Wdouble-promotion -Wshadow, and NO include path at all: its
# project includes are found next to it, and they include <cmath> or <math.h>
# only. The object's undefined symbols must then be libm functions only (no
# operator new, no __cxa_* exception or RTTI support, no std:: symbols).
#   cmake -DCXX=<C++ compiler> -DCC=<C compiler> -DNM=<nm> -DSRC=<project root> -DOUT=<scratch dir> -P check.cmake
#
# -ffreestanding (__STDC_HOSTED__ = 0, implies -fno-builtin) does not break <cmath>
# with Debian's GCC 12: which headers libstdc++ offers is fixed when it is
# configured (_GLIBCXX_HOSTED), so <cmath> still works and still wraps the C
# library's <math.h>, as it does on a firmware toolchain (newlib, picolibc).
# The flags below are therefore the whole claim, with no fallback needed.
cmake_minimum_required(VERSION 3.18)

foreach(var CXX CC NM SRC OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
# -DMECHANISMS=<folder>[;...] limits the check to those folders of generated/
# (the CTest run takes mepam: compiling every shipped model would triple it).
if(NOT DEFINED MECHANISMS OR "${MECHANISMS}" STREQUAL "")
  set(MECHANISMS "*")
endif()
set(cpp_sources "")
set(c_sources "")
foreach(mechanism IN LISTS MECHANISMS)
  file(GLOB found_cpp ${SRC}/generated/${mechanism}/*/*.cpp)
  file(GLOB found_c ${SRC}/generated/${mechanism}/c/*.c)
  list(APPEND cpp_sources ${found_cpp})
  list(APPEND c_sources ${found_c})
endforeach()
if(NOT cpp_sources OR NOT c_sources)
  message(FATAL_ERROR "no generated/<mechanism>/<mode>/*.cpp or generated/<mechanism>/c/*.c")
endif()

set(warnings -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror)
# libm, float and double (GCC may fuse sin and cos into sincos).
set(allowed "^(a?sin|a?cos|a?tan|atan2|sincos|sqrt|cbrt|hypot|exp|log|pow|fabs|fmod)f?$")
# What a source or the headers beside it may include.
set(cpp_includes "<cmath>|\"common\\.hpp\"|\"[a-z_]+\\.hpp\"|\"\\.\\./[a-z_]+_capi\\.h\"")
set(c_includes "<math\\.h>|\"[a-z_]+\\.h\"")

set(checked 0)
foreach(source ${cpp_sources} ${c_sources})
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(name ${source} NAME)
  get_filename_component(stem ${source} NAME_WE)
  if(name MATCHES "\\.c$")
    set(allowed_includes "${c_includes}")
    set(compile ${CC} -std=c99 -ffreestanding -O1 ${warnings})
    file(GLOB headers ${dir}/*.h)
  else()
    set(allowed_includes "${cpp_includes}")
    set(compile ${CXX} -std=c++17 -ffreestanding -fno-exceptions -fno-rtti -O1 ${warnings})
    file(GLOB headers ${dir}/${stem}.hpp ${dir}/common.hpp ${dir}/../*_capi.h)
  endif()
  file(STRINGS ${source} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(h ${headers})
    file(STRINGS ${h} more REGEX "^[ \t]*#[ \t]*include")
    list(APPEND includes ${more})
  endforeach()
  foreach(line ${includes})
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*(${allowed_includes})")
      message(FATAL_ERROR "${source}: unexpected include: ${line}")
    endif()
  endforeach()

  get_filename_component(mode_dir ${dir} NAME)
  set(object ${OUT}/${mode_dir}_${stem}.o)
  execute_process(
    COMMAND ${compile} -c ${source} -o ${object}
    WORKING_DIRECTORY ${OUT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${source} does not compile freestanding and warning-free:\n${out}${err}")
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
    message(FATAL_ERROR "${source}: the object needs more than libm: ${bad}")
  endif()
  math(EXPR checked "${checked} + 1")
endforeach()
message(STATUS "${checked} generated sources compile freestanding and warning-free; undefined symbols are libm's only")
