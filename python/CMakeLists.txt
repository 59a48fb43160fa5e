# `import pkmdyn`: the pybind11 module over pkmdyn::api, built into
# build/python (PYTHONPATH=build/python python3 -c 'import pkmdyn') and
# installed where Debian's python3 finds it.
add_library(pkmdyn_python MODULE pkmdyn_module.cpp)
target_link_libraries(pkmdyn_python PRIVATE pkmdyn_api pybind11::module PRIVATE pkmdyn_warnings)
if(TARGET generated_mepam)
  target_link_libraries(pkmdyn_python PRIVATE generated_mepam)
  target_compile_definitions(pkmdyn_python PRIVATE PKMDYN_HAVE_COMPILED_MEPAM=1)
endif()
set_target_properties(pkmdyn_python PROPERTIES
  OUTPUT_NAME pkmdyn PREFIX "" SUFFIX "${PYTHON_MODULE_EXTENSION}"
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden)
# Debian's python3 reads /usr/lib/python3/dist-packages under /usr and
# /usr/local/lib/python3.X/dist-packages under /usr/local.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(pkmdyn_python_default_dir lib/python3/dist-packages)
else()
  set(pkmdyn_python_default_dir lib/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/dist-packages)
endif()
set(PKMDYN_PYTHON_INSTALL_DIR ${pkmdyn_python_default_dir} CACHE STRING "where cmake --install puts the pkmdyn module")
install(TARGETS pkmdyn_python LIBRARY DESTINATION ${PKMDYN_PYTHON_INSTALL_DIR})

if(PKMDYN_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PKMDYN_CLI=$<TARGET_FILE:pkmdyn>;PKMDYN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
