# Eigen-only runtime: numeric kinematics and thin wrappers over the generated code.
add_library(runtime STATIC
  src/kinematics.cpp
  src/forward_geometry.cpp
  src/simulation.cpp
)
add_library(pkmdyn::runtime ALIAS runtime)
target_include_directories(runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(runtime PUBLIC pkmdyn::common pkmdyn::legs Eigen3::Eigen PRIVATE pkmdyn_warnings)
set_target_properties(runtime PROPERTIES OUTPUT_NAME pkmdyn_runtime)
install(TARGETS runtime EXPORT pkmdynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
