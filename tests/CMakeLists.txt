# One Catch2 executable per unit: tests/<unit>_test.cpp.
find_package(Catch2 2 REQUIRED)
add_library(pkmdyn_catch_main OBJECT catch_main.cpp)
target_link_libraries(pkmdyn_catch_main PUBLIC Catch2::Catch2)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE pkmdyn_catch_main generator runtime pkmdyn_warnings)
  if(TARGET reference)
    target_link_libraries(${name} PRIVATE reference)
  endif()
  if(TARGET generated_mepam)
    target_link_libraries(${name} PRIVATE generated_mepam)
  endif()
  target_compile_definitions(${name} PRIVATE
    PKMDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PKMDYN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# generated/ equals what `pkmdyn generate` writes for configs/mepam.yaml (tests/golden.cmake).
add_test(NAME generated_golden COMMAND ${CMAKE_COMMAND} -DPKMDYN=$<TARGET_FILE:pkmdyn> -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/golden -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)

# The operation counts may only fall (docs/opcounts-baseline.json).
add_test(NAME opcounts_baseline
         COMMAND ${CMAKE_COMMAND} -DPKMDYN=$<TARGET_FILE:pkmdyn> -DBASELINE=${PROJECT_SOURCE_DIR}/docs/opcounts-baseline.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/opcounts_baseline.cmake)
