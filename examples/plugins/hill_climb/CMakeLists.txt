# An out-of-tree learning solver (stochastic hill climbing over a controller's parameters) that
# writes no files: it returns its learning curve and timings as data. Built with the libmdp tree
# (into the build folder, where tests/solver_plugin/hill-climb.yaml finds it), or alone against the
# installed libmdp package:
#   cmake -S examples/plugins/hill_climb -B build-hill-climb -DCMAKE_PREFIX_PATH=<libmdp prefix>
#   cmake --build build-hill-climb
cmake_minimum_required(VERSION 3.25)
project(mdp_hill_climb LANGUAGES CXX)
if(NOT TARGET libmdp::core)
  set(CMAKE_CXX_STANDARD 20)
  find_package(libmdp REQUIRED)
endif()
add_library(mdp_hill_climb MODULE hill_climb.cpp)
target_compile_options(mdp_hill_climb PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(mdp_hill_climb PRIVATE libmdp::core)
if(DEFINED MDP_EXAMPLE_PLUGIN_DIR)
  set_target_properties(mdp_hill_climb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MDP_EXAMPLE_PLUGIN_DIR})
endif()
