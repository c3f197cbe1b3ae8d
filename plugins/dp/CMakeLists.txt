# mdp_dp: the dynamic-programming solver (backward induction on a grid; the `optimal` yardstick).
mdp_add_module(NAME mdp_dp EXPORT_NAME dp
  SOURCES options.cpp layout.cpp slice_solver.cpp policy.cpp policy_file.cpp solver.cpp
  PUBLIC_DEPS mdp_core)

# mdp-dp: the oracle on the command line (figures for docs/dp.md).
add_executable(mdp-dp tool/main.cpp)
target_link_libraries(mdp-dp PRIVATE mdp_plugins_all CLI11::CLI11 mdp_warnings)
