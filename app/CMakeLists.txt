file(GLOB MDP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mdp ${MDP_APP_SOURCES})
target_link_libraries(mdp PRIVATE mdp_plugins_all mdp_runs CLI11::CLI11 nlohmann_json::nlohmann_json mdp_warnings)
# The program lives at build/mdp, as the docs say.
set_target_properties(mdp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} ENABLE_EXPORTS ON)
install(TARGETS mdp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# MPI scale-out of `mdp sweep` (docs/mpi.md): on where the MPI C library is found, off otherwise.
# FindMPI's C component needs the C language; only this target uses it.
option(MDP_MPI "Distribute mdp sweep over MPI ranks (needs an MPI C library, e.g. libopenmpi-dev)" ON)
set(MDP_WITH_MPI OFF)
if(MDP_MPI)
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(MDP_WITH_MPI ON)
    target_link_libraries(mdp PRIVATE MPI::MPI_C)
    target_compile_definitions(mdp PRIVATE MDP_HAVE_MPI=1)
  else()
    message(STATUS "MDP_MPI: no MPI C library found; mdp sweep runs in one process")
  endif()
endif()
# tests/mpi reads this.
set(MDP_WITH_MPI ${MDP_WITH_MPI} CACHE INTERNAL "mdp is built with MPI")

# report.html (issue 30): the Chart.js vendored from npm (cmake/MdpChartJs.cmake), the page's own
# script and style compiled in, and the commit run.json records.
include(MdpChartJs)
mdp_fetch_chartjs(MDP_CHARTJS_JS MDP_CHARTJS_LICENCE)
set(MDP_REPORT_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/report/report.js ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css)
set(embedded "${CMAKE_CURRENT_SOURCE_DIR}/report/report.js|${CMAKE_CURRENT_SOURCE_DIR}/report/report.css")
if(MDP_CHARTJS_JS)
  string(APPEND embedded "|${MDP_CHARTJS_JS}|${MDP_CHARTJS_LICENCE}")
  list(APPEND MDP_REPORT_ASSETS ${MDP_CHARTJS_JS} ${MDP_CHARTJS_LICENCE})
else()
  string(APPEND embedded "|-|-")
endif()
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${assets_cpp} "-DNAMES=report_js|report_css|chartjs|chartjs_licence"
          "-DFILES=${embedded}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${MDP_REPORT_ASSETS} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake VERBATIM)
set(version_cpp ${CMAKE_CURRENT_BINARY_DIR}/git_version.cpp)
add_custom_target(mdp_git_version BYPRODUCTS ${version_cpp}
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  VERBATIM)
target_sources(mdp PRIVATE ${assets_cpp} ${version_cpp})
add_dependencies(mdp mdp_git_version)
