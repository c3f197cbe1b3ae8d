# Derived features' expressions (features.cpp): Debian's libmuparser-dev (the Makefile's DEB_PACKAGES).
find_package(muparser REQUIRED)
mdp_add_module(NAME mdp_rl EXPORT_NAME rl
  SOURCES register.cpp tile_coder.cpp q_function.cpp learning_config.cpp row_kernels.cpp trace_store.cpp td_learner.cpp
          td_solver.cpp training.cpp schedule.cpp features.cpp tile_memory.cpp
  PUBLIC_DEPS mdp_core mdp_runs)  # (mdp_runs: the forwarding header rl/train.hpp)
target_link_libraries(mdp_rl PRIVATE muparser::muparser)

if(MDP_BUILD_BENCH)
  add_executable(mdp-rl-bench bench/bench_learn.cpp)
  target_link_libraries(mdp-rl-bench PRIVATE mdp_plugins_all)
  set_target_properties(mdp-rl-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
if(MDP_BUILD_BENCH)
  add_executable(mdp-rl-mc-validate bench/mc_validate.cpp)
  target_link_libraries(mdp-rl-mc-validate PRIVATE mdp_plugins_all)
  set_target_properties(mdp-rl-mc-validate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
if(MDP_BUILD_BENCH)
  add_executable(mdp-rl-td-bench bench/td_bench.cpp)
  target_link_libraries(mdp-rl-td-bench PRIVATE mdp_plugins_all)
  set_target_properties(mdp-rl-td-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
# The row kernels must compute the scalar code's bits at every vector width: AVX-512F implies FMA,
# and a contracted multiply-add would round differently (the rows would drift from the weights).
set_source_files_properties(row_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
