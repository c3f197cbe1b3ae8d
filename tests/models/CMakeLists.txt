if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

add_executable(test_models
  test_thermal_network.cpp
  test_equivalent_temperature.cpp
  test_psychrometrics.cpp
)
target_link_libraries(test_models PRIVATE libmdp::models GTest::gtest_main)
# The models throw mdp::Error (header-only mdp/error.hpp).
target_include_directories(test_models PRIVATE $<TARGET_PROPERTY:mdp_core,INTERFACE_INCLUDE_DIRECTORIES>)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_models PRIVATE -Wall -Wextra -Wpedantic)
endif()
gtest_discover_tests(test_models DISCOVERY_TIMEOUT 60)
