# The library facade the CLI and the Python module share.
add_library(pkmdyn_api STATIC src/mechanism.cpp src/evaluator.cpp src/model.cpp src/compiled_function.cpp
                              src/torques.cpp src/generation.cpp src/identify.cpp src/simulate.cpp)
add_library(pkmdyn::api ALIAS pkmdyn_api)
target_include_directories(pkmdyn_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pkmdyn_api PUBLIC generator runtime pkmdyn::identification pkmdyn::io PRIVATE pkmdyn_warnings)
set_target_properties(pkmdyn_api PROPERTIES OUTPUT_NAME pkmdyn_api EXPORT_NAME api)
install(TARGETS pkmdyn_api EXPORT pkmdynApiTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
