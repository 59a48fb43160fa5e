# The pkmdyn command line: argument handling and printing over pkmdyn::api,
# one file per subcommand.
add_executable(pkmdyn
  pkmdyn/main.cpp
  pkmdyn/cli_common.cpp
  pkmdyn/cmd_generate.cpp
  pkmdyn/cmd_report.cpp
  pkmdyn/cmd_torques.cpp
  pkmdyn/cmd_baseparams.cpp
  pkmdyn/cmd_kinematics.cpp
  pkmdyn/cmd_identify.cpp
  pkmdyn/cmd_export_mjcf.cpp
  pkmdyn/cmd_simulate.cpp
)
target_link_libraries(pkmdyn PRIVATE pkmdyn_api CLI11::CLI11 fmt::fmt pkmdyn_warnings)
target_compile_definitions(pkmdyn PRIVATE
  PKMDYN_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/configs/mepam.yaml"
  PKMDYN_INSTALLED_CONFIG="${CMAKE_INSTALL_FULL_DATADIR}/pkmdyn/configs/mepam.yaml")
if(TARGET reference)
  target_link_libraries(pkmdyn PRIVATE reference)
  target_compile_definitions(pkmdyn PRIVATE PKMDYN_HAVE_MUJOCO=1)
endif()
install(TARGETS pkmdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
