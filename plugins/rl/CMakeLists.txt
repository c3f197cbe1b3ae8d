add_library(mdp_rl register.cpp tile_coder.cpp q_function.cpp sarsa.cpp sarsa_solver.cpp train.cpp)
target_include_directories(mdp_rl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mdp_rl PUBLIC mdp_core)
