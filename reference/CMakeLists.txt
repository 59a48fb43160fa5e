# The MuJoCo oracle, for tests, export-mjcf and the benchmark: it links the
# numeric description (pkmdyn::common), Eigen and MuJoCo, nothing of the library
# it checks, and is not installed. Debian's mujoco CMake package names include
# paths of optional -dev packages (libqhull_r); the library and header are all
# the reference needs.
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(NOT MUJOCO_LIBRARY OR NOT MUJOCO_INCLUDE_DIR)
  message(STATUS "reference: MuJoCo not found; the oracle and what needs it are not built")
  return()
endif()
add_library(reference STATIC
  src/branch_rules.cpp
  src/reference_mujoco.cpp
  src/reference_simulation.cpp
)
target_include_directories(reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(reference SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(reference PUBLIC pkmdyn::common Eigen3::Eigen ${MUJOCO_LIBRARY} PRIVATE pkmdyn_warnings)
