# mdp_optim: NLopt tuning of controller parameters (registered as the `nlopt-tune` solver) and successive
# halving over a learning solver's settings (`mdp tune --solver`).
mdp_add_module(NAME mdp_optim EXPORT_NAME optim SOURCES src/tune.cpp src/solver.cpp src/learner_tune.cpp
  PUBLIC_DEPS mdp_core PRIVATE_DEPS NLopt::nlopt_cxx)
