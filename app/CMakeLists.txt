file(GLOB MDP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mdp ${MDP_APP_SOURCES})
target_link_libraries(mdp PRIVATE mdp_plugins_all CLI11::CLI11 nlohmann_json::nlohmann_json)
# The program lives at build/mdp, as the docs say.
set_target_properties(mdp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} ENABLE_EXPORTS ON)
install(TARGETS mdp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
