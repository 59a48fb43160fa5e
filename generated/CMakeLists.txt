# Checked-in output of `pkmdyn generate` for configs/mepam.yaml (never edited by hand).
file(GLOB generated_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(generated_sources)
  add_library(generated_mepam STATIC ${generated_sources})
  target_include_directories(generated_mepam PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pkmdyn/generated>)
endif()
