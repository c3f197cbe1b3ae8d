# mdp_optim: NLopt tuning of controller parameters, registered as the `nlopt-tune` solver.
mdp_add_module(NAME mdp_optim EXPORT_NAME optim SOURCES src/tune.cpp src/solver.cpp
  PUBLIC_DEPS mdp_core PRIVATE_DEPS NLopt::nlopt_cxx)
