# An out-of-tree reward plugin. Built with the libmdp tree (into the build folder, where
# examples/cabin/fan-noise.yaml finds it), or alone against the installed libmdp package:
#   cmake -S examples/plugins/fan_noise -B build-fan-noise -DCMAKE_PREFIX_PATH=<libmdp prefix>
#   cmake --build build-fan-noise
cmake_minimum_required(VERSION 3.25)
project(mdp_fan_noise LANGUAGES CXX)
if(NOT TARGET libmdp::core)
  set(CMAKE_CXX_STANDARD 20)
  find_package(libmdp REQUIRED)
endif()
add_library(mdp_fan_noise MODULE fan_noise.cpp)
target_compile_options(mdp_fan_noise PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(mdp_fan_noise PRIVATE libmdp::core)
if(DEFINED MDP_EXAMPLE_PLUGIN_DIR)
  set_target_properties(mdp_fan_noise PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MDP_EXAMPLE_PLUGIN_DIR})
endif()
