add_executable(test_optim test_tune.cpp test_concurrent_builds.cpp test_learner_tune.cpp test_fit.cpp
                          test_fit_signals.cpp)
target_link_libraries(test_optim PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_optim PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_optim DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded)
