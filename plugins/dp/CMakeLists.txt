# mdp_dp: the dynamic-programming solver (backward induction on a grid; the `optimal` yardstick).
add_library(mdp_dp
  options.cpp
  layout.cpp
  slice_solver.cpp
  policy.cpp
  policy_file.cpp
  solver.cpp
)
target_include_directories(mdp_dp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mdp_dp PUBLIC mdp_core)

# mdp-dp: the oracle on the command line (figures for docs/dp.md).
add_executable(mdp-dp tool/main.cpp)
target_link_libraries(mdp-dp PRIVATE mdp_plugins_all CLI11::CLI11)
