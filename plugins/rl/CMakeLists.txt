add_library(mdp_rl register.cpp tile_coder.cpp q_function.cpp sarsa.cpp block_sum.cpp sarsa_solver.cpp train.cpp)
target_include_directories(mdp_rl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mdp_rl PUBLIC mdp_core)

if(MDP_BUILD_BENCH)
  add_executable(mdp-rl-bench bench/bench_learn.cpp)
  target_link_libraries(mdp-rl-bench PRIVATE mdp_plugins_all)
  set_target_properties(mdp-rl-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
