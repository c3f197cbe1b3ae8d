# Each module is its own library with one explicit registration function; mdp_plugins_all links
# them and calls every registration function (plugins/all.cpp).
add_subdirectory(classic)      # mdp_classic: Mountain Car, step-cost reward
add_subdirectory(cabin)        # mdp_cabin: thermal-network transition, comfort/energy reward, ET sensor
add_subdirectory(rl)           # mdp_rl: tile coding, the TD learners, policy files
add_subdirectory(controllers)  # mdp_controllers: bang-bang, proportional, commercial, fuzzy
add_subdirectory(dp)           # mdp_dp: dynamic programming on a grid (the `optimal` yardstick)
add_subdirectory(mpc)          # mdp_mpc: model-predictive control on the problem's own model

# mdp_plugins_all: every bundled module and one call that registers them all (libmdp::plugins).
mdp_add_module(NAME mdp_plugins_all EXPORT_NAME plugins SOURCES all.cpp
  PUBLIC_DEPS mdp_core mdp_classic mdp_cabin mdp_rl mdp_controllers mdp_dp mdp_mpc mdp_optim)
