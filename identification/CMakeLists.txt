# Identification of the base parameters: weighted least squares on a stacked
# regressor that is passed in as a callable (no GiNaC needed).
add_library(pkmdyn_identification STATIC src/identify.cpp)
add_library(pkmdyn::identification ALIAS pkmdyn_identification)
target_include_directories(pkmdyn_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pkmdyn_identification PUBLIC pkmdyn::io pkmdyn::runtime Eigen3::Eigen PRIVATE pkmdyn_warnings)
set_target_properties(pkmdyn_identification PROPERTIES OUTPUT_NAME pkmdyn_identification EXPORT_NAME identification)
install(TARGETS pkmdyn_identification EXPORT pkmdynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
