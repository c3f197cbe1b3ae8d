# mdp_mpc: model-predictive control on the problem's own model (exact tree search, NLopt relaxation).
mdp_add_module(NAME mdp_mpc EXPORT_NAME mpc
  SOURCES src/options.cpp src/tree_search.cpp src/relaxation.cpp src/controller.cpp src/register.cpp
  PUBLIC_DEPS mdp_core PRIVATE_DEPS NLopt::nlopt_cxx)

if(MDP_BUILD_BENCH)
  # mdp-mpc-bench: time per decision on one core (docs/mpc.md).
  add_executable(mdp-mpc-bench bench/bench_mpc.cpp)
  target_link_libraries(mdp-mpc-bench PRIVATE mdp_plugins_all mdp_warnings)
  set_target_properties(mdp-mpc-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
