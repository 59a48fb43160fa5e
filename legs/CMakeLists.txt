# Leg types, one header each (docs/legs.md): recognition from the KK table,
# the closed-form inverse geometry written once as a template on the scalar,
# margins and column names. Header-only, no GiNaC: the generator instantiates
# it with its program's expressions, the runtime with double.
add_library(pkmdyn_legs INTERFACE)
add_library(pkmdyn::legs ALIAS pkmdyn_legs)
target_include_directories(pkmdyn_legs INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pkmdyn_legs INTERFACE pkmdyn::common)
set_target_properties(pkmdyn_legs PROPERTIES EXPORT_NAME legs)
install(TARGETS pkmdyn_legs EXPORT pkmdynTargets)
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
