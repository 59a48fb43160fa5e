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
  models.cpp
  generate.cpp
  regressor.cpp
)
target_include_directories(generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(generator PUBLIC pkmdyn::common PkgConfig::GINAC yaml-cpp fmt::fmt Eigen3::Eigen
                                PRIVATE pkmdyn_warnings)
