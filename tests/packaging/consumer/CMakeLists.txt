# A project that uses an installed pkmdyn, as a user's would:
#   cmake -S tests/packaging/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
# Run by the CTest packaging_consumer (tests/packaging/install_and_build.cmake).
cmake_minimum_required(VERSION 3.18)
project(pkmdyn_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pkmdyn 0.1 REQUIRED)

add_executable(pkmdyn_consumer main.cpp)
target_link_libraries(pkmdyn_consumer PRIVATE pkmdyn::runtime pkmdyn::generated_mepam)
# The library: load the installed config, derive, evaluate (pkg-config gives only the runtime).
if(NOT pkmdyn_api_FOUND)
  message(FATAL_ERROR "pkmdyn::api is not in the installed package")
endif()
target_link_libraries(pkmdyn_consumer PRIVATE pkmdyn::api)
target_compile_definitions(pkmdyn_consumer PRIVATE PKMDYN_CONSUMER_API=1
                           PKMDYN_CONFIG="${pkmdyn_CONFIG_DIR}/mepam.yaml")
