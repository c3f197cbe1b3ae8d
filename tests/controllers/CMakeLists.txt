add_executable(test_controllers test_laws.cpp test_fuzzy.cpp test_parameter_files.cpp test_parameter_set.cpp
                                test_evaluate_cli.cpp test_zoned.cpp test_supervisor.cpp)
target_include_directories(test_controllers PRIVATE ${PROJECT_SOURCE_DIR}/plugins/controllers)
target_link_libraries(test_controllers PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_controllers PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>")
gtest_discover_tests(test_controllers DISCOVERY_TIMEOUT 60)
