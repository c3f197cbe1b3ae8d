# libmdp physics models: lumped RC thermal network + comfort metrics.
# Depends only on Eigen3, Boost (header-only Boost.Graph) and libmdp's header-only mdp/error.hpp.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
if(NOT TARGET Boost::headers)
  find_package(Boost REQUIRED)
endif()

add_library(mdp_models STATIC
  src/thermal_network.cpp
  src/equivalent_temperature.cpp
  src/ev_cabin.cpp
)
add_library(libmdp::models ALIAS mdp_models)
set_target_properties(mdp_models PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME models
)
target_compile_features(mdp_models PUBLIC cxx_std_20)
target_include_directories(mdp_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
)
# Public headers include neither Eigen nor Boost; Eigen stays PUBLIC for users that want it.
target_link_libraries(mdp_models PUBLIC Eigen3::Eigen PRIVATE Boost::headers $<BUILD_INTERFACE:mdp_warnings>)
# The models throw mdp::Error; mdp/error.hpp is header-only, so the core's headers suffice (no link to libmdp).
target_include_directories(mdp_models PRIVATE $<TARGET_PROPERTY:mdp_core,INTERFACE_INCLUDE_DIRECTORIES>)

include(GNUInstallDirs)
install(TARGETS mdp_models EXPORT libmdpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Optional micro-benchmark (not built by default: `cmake --build . --target bench_thermal`).
if(NOT DEFINED MDP_BUILD_BENCH OR MDP_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_thermal EXCLUDE_FROM_ALL bench/bench_thermal.cpp)
    target_link_libraries(bench_thermal PRIVATE mdp_models benchmark::benchmark)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_compile_options(bench_thermal PRIVATE -Wall -Wextra -Wpedantic)
    endif()
  endif()
endif()
