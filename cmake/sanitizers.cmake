# Sanitizer builds (docs/robustness.md):
#   cmake -B build-asan -DPKMDYN_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo
# PKMDYN_SANITIZE is empty (the default: no sanitizer), address, undefined or
# address,undefined. The flags are set per target by pkmdyn_sanitize(<target>),
# never directory-wide. Included right after pkmdyn_warnings is defined, it
# applies itself to that interface target, which every target of the project
# links (generator, runtime, reference, tools, tests, bench); the generated
# code (generated_mepam) and third-party libraries stay uninstrumented.
# UBSan findings abort (-fno-sanitize-recover) so that a test fails on them.
set(PKMDYN_SANITIZE "" CACHE STRING "Sanitizers: empty, address, undefined or address,undefined")
set_property(CACHE PKMDYN_SANITIZE PROPERTY STRINGS "" address undefined "address,undefined")
if(NOT PKMDYN_SANITIZE STREQUAL "" AND NOT PKMDYN_SANITIZE MATCHES "^(address|undefined|address,undefined|undefined,address)$")
  message(FATAL_ERROR "PKMDYN_SANITIZE='${PKMDYN_SANITIZE}': expected empty, address, undefined or address,undefined")
endif()

function(pkmdyn_sanitize target)
  if(PKMDYN_SANITIZE STREQUAL "")
    return()
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PRIVATE)
  endif()
  set(flags -fsanitize=${PKMDYN_SANITIZE} -fno-omit-frame-pointer)
  if(PKMDYN_SANITIZE MATCHES "undefined")
    list(APPEND flags -fno-sanitize-recover=undefined)
  endif()
  target_compile_options(${target} ${scope} ${flags})
  target_link_options(${target} ${scope} -fsanitize=${PKMDYN_SANITIZE})
endfunction()

if(TARGET pkmdyn_warnings)
  pkmdyn_sanitize(pkmdyn_warnings)
  if(NOT PKMDYN_SANITIZE STREQUAL "")
    message(STATUS "pkmdyn: sanitizers ${PKMDYN_SANITIZE} on every target linking pkmdyn_warnings")
  endif()
endif()
