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
# reference_*.hpp stay behind: the MuJoCo reference is a test oracle, not installed.
install(DIRECTORY include/pkmdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "reference_mujoco.hpp" EXCLUDE PATTERN "reference_simulation.hpp" EXCLUDE)

# Independent numeric reference (MuJoCo): shares no derivation with the generator.
# Debian's mujoco CMake package names include paths of optional -dev packages
# (libqhull_r); the library and header are all the reference needs.
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
  add_library(reference STATIC
    src/reference_mujoco.cpp
    src/reference_simulation.cpp
  )
  target_include_directories(reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(reference SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(reference PUBLIC runtime ${MUJOCO_LIBRARY} PRIVATE pkmdyn_warnings)
endif()
