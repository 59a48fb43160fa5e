# The GiNaC-based generator: mechanism loading, derivation, optimisation, emission.
add_library(generator STATIC
  expression.cpp
  mechanism.cpp
  trajectory_loader.cpp
  slp.cpp
  kk.cpp
  kinematics.cpp
  ldlt.cpp
  direct_dynamics.cpp
  jm_transpose.cpp
  newton_euler.cpp
  khalil_ibrahim.cpp
  noc.cpp
  energy.cpp
  base_params.cpp
  ir.cpp
  backends/body.cpp
  backends/text.cpp
  backends/registry.cpp
  backends/cpp/printer.cpp
  backends/c/printer.cpp
  function_spec.cpp
  models.cpp
  reference_pose.cpp
  generate.cpp
  regressor.cpp
)
target_include_directories(generator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(generator PUBLIC pkmdyn::common pkmdyn::legs pkmdyn::runtime PkgConfig::GINAC yaml-cpp fmt::fmt Eigen3::Eigen
                                PRIVATE pkmdyn_warnings)
# Installed with pkmdyn::api (export set pkmdynApiTargets: it needs GiNaC, yaml-cpp, fmt).
set_target_properties(generator PROPERTIES OUTPUT_NAME pkmdyn_generator)
install(TARGETS generator EXPORT pkmdynApiTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
