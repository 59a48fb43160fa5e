# generated/<mechanism>/ holds what `pkmdyn generate --out generated/<mechanism>`
# writes (tests/golden.cmake); its libraries are defined here so the folder
# stays byte-identical to that output.
#   generated_<mechanism>    the C++ backend: <mode>/<function>.cpp, umbrella
#                            headers <mechanism>_<mode>.hpp, <mechanism>_fixed_capi.h
#   generated_<mechanism>_c  the C99 backend: c/<mechanism>_<mode>_<function>.c
function(pkmdyn_add_generated mechanism)
  set(dir ${PROJECT_SOURCE_DIR}/generated/${mechanism})
  set(include_dest ${CMAKE_INSTALL_INCLUDEDIR}/pkmdyn/generated/${mechanism})
  file(GLOB cpp_sources CONFIGURE_DEPENDS ${dir}/*/*.cpp)
  if(cpp_sources)
    add_library(generated_${mechanism} STATIC ${cpp_sources})
    target_include_directories(generated_${mechanism} PUBLIC
      $<BUILD_INTERFACE:${dir}> $<INSTALL_INTERFACE:${include_dest}>)
    set_target_properties(generated_${mechanism} PROPERTIES OUTPUT_NAME pkmdyn_generated_${mechanism})
    install(TARGETS generated_${mechanism} EXPORT pkmdynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  file(GLOB c_sources CONFIGURE_DEPENDS ${dir}/c/*.c)
  if(c_sources)
    add_library(generated_${mechanism}_c STATIC ${c_sources})
    set_target_properties(generated_${mechanism}_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                        OUTPUT_NAME pkmdyn_generated_${mechanism}_c)
    target_include_directories(generated_${mechanism}_c PUBLIC
      $<BUILD_INTERFACE:${dir}/c> $<INSTALL_INTERFACE:${include_dest}/c>)
    target_link_libraries(generated_${mechanism}_c PUBLIC m)
    install(TARGETS generated_${mechanism}_c EXPORT pkmdynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  install(DIRECTORY ${dir}/ DESTINATION ${include_dest}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.cpp" PATTERN "*.h" PATTERN "*.c")
endfunction()

file(GLOB generated_mechanisms LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/generated
     CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*)
# Libraries for the folders named here (the others are shipped as source: a
# firmware project compiles the files it calls). `-DPKMDYN_GENERATED_LIBRARIES=
# mepam;gough_stewart` builds the Gough–Stewart one too.
set(PKMDYN_GENERATED_LIBRARIES "mepam" CACHE STRING "folders of generated/ to build libraries for")
foreach(mechanism ${generated_mechanisms})
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/generated/${mechanism} AND mechanism IN_LIST PKMDYN_GENERATED_LIBRARIES)
    pkmdyn_add_generated(${mechanism})
  endif()
endforeach()
