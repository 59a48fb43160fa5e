# The CSV schema of torques and simulate, sample reading, atomic files, plots.
add_library(pkmdyn_io STATIC src/csv.cpp src/files.cpp src/plot.cpp)
add_library(pkmdyn::io ALIAS pkmdyn_io)
target_include_directories(pkmdyn_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pkmdyn_io PUBLIC pkmdyn::common PRIVATE pkmdyn::legs pkmdyn_warnings)
set_target_properties(pkmdyn_io PROPERTIES OUTPUT_NAME pkmdyn_io EXPORT_NAME io)
install(TARGETS pkmdyn_io EXPORT pkmdynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
