add_library(mdp_optim src/tune.cpp src/solver.cpp)
target_include_directories(mdp_optim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_optim PUBLIC mdp_core PRIVATE NLopt::nlopt_cxx)
