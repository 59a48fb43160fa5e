# Eigen-only runtime: numeric kinematics and thin wrappers over the generated code.
add_library(runtime STATIC
  src/kinematics.cpp
)
add_library(pkmdyn::runtime ALIAS runtime)
target_include_directories(runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(runtime PUBLIC pkmdyn::common Eigen3::Eigen PRIVATE pkmdyn_warnings)

# Independent numeric reference (MuJoCo): shares no derivation with the generator.
find_package(mujoco QUIET)
if(mujoco_FOUND)
  add_library(reference STATIC
    src/reference_mujoco.cpp
  )
  target_include_directories(reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(reference PUBLIC runtime mujoco::mujoco PRIVATE pkmdyn_warnings)
endif()
