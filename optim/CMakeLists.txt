# mdp_optim: NLopt tuning of controller parameters (registered as the `nlopt-tune` solver), successive
# halving over a learning solver's settings (`mdp tune --solver`), and model calibration (`mdp fit`).
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
mdp_add_module(NAME mdp_optim EXPORT_NAME optim SOURCES src/tune.cpp src/solver.cpp src/learner_tune.cpp src/fit.cpp src/fit_bootstrap.cpp
  PUBLIC_DEPS mdp_core PRIVATE_DEPS NLopt::nlopt_cxx Eigen3::Eigen)
if(MDP_BUILD_BENCH)
  # mdp-fit-bench: CPU time of one calibration on one core (docs/calibration.md).
  add_executable(mdp-fit-bench bench/bench_fit.cpp)
  target_link_libraries(mdp-fit-bench PRIVATE mdp_plugins_all mdp_warnings)
  set_target_properties(mdp-fit-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
