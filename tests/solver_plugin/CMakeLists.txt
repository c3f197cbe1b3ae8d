# A solver from outside the tree that writes no files (examples/plugins/hill_climb) gets its learning
# curve in `mdp compare` (issue 25). An end-to-end compare: Release trees only (the sanitizer, TSan and
# fuzz trees leave it out; it also skips under MDP_SANITIZED=1).
if(MDP_SANITIZE OR MDP_TSAN OR MDP_FUZZ OR NOT TARGET mdp_hill_climb)
  return()
endif()
add_executable(test_solver_plugin test_solver_plugin.cpp)
target_include_directories(test_solver_plugin PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
target_link_libraries(test_solver_plugin PRIVATE mdp_plugins_all mdp_runs GTest::gtest_main)
target_compile_definitions(test_solver_plugin PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MDP_BINARY="$<TARGET_FILE:mdp>" MDP_HILL_CLIMB="$<TARGET_FILE:mdp_hill_climb>")
add_dependencies(test_solver_plugin mdp mdp_hill_climb)
gtest_discover_tests(test_solver_plugin DISCOVERY_TIMEOUT 60 PROPERTIES LABELS compare TIMEOUT 300)
