add_library(mdp_core SHARED
  src/config.cpp src/space.cpp src/registry.cpp src/core_plugins.cpp src/problem.cpp src/evaluate.cpp
  src/controller_spec.cpp src/io.cpp src/parallel.cpp src/progress.cpp src/stop.cpp src/report_spec.cpp
  src/objective.cpp src/experiment.cpp src/stats.cpp src/search_space.cpp src/plant_variation.cpp src/reward_bounds.cpp
  src/planning_step.cpp src/signals.cpp src/fit_spec.cpp src/run_log.cpp src/observation.cpp src/fitted_plants.cpp
  src/training_log.cpp)
add_library(libmdp::core ALIAS mdp_core)
set_target_properties(mdp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME mdp VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(mdp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# muparser: the observation section's derived features (Debian's libmuparser-dev); Eigen (header-only,
# private): the Cholesky factor of a fit's covariance (plant_variation.from_fit).
find_package(muparser REQUIRED)
target_link_libraries(mdp_core PUBLIC yaml-cpp fmt::fmt Threads::Threads PRIVATE Boost::boost muparser::muparser Eigen3::Eigen
  ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:mdp_warnings>)
install(TARGETS mdp_core EXPORT libmdpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
