# End-to-end tests of the `mdp` program (issue 6): compare --quick and its outputs, the solver
# benchmark (--solvers), sweep resumability, bad input; plus the benchmark's cost reader, compiled
# in from app/ (the program's sources are not a library).
file(GLOB APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_app ${APP_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/app/compare_solvers.cpp
                        ${PROJECT_SOURCE_DIR}/app/numeric_csv.cpp ${PROJECT_SOURCE_DIR}/app/plot.cpp)
target_include_directories(test_app PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(test_app PRIVATE mdp_plugins_all mdp_runs nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_app PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>")
add_dependencies(test_app mdp)
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded TIMEOUT 600)

# No function in app/ over 150 lines (issue 16), checked so it stays true.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME app_function_length COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py
                                            --max 150 ${PROJECT_SOURCE_DIR}/app)
endif()
