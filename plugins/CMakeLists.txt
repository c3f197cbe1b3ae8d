# Each module is its own library with one explicit registration function; mdp_plugins_all links
# them and calls every registration function (plugins/all.cpp).
add_library(mdp_classic classic/mountain_car.cpp)
target_include_directories(mdp_classic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_classic PUBLIC mdp_core)

add_subdirectory(cabin)        # mdp_cabin: thermal-network transition, comfort/energy reward, ET sensor
add_subdirectory(rl)           # mdp_rl: tile coding, Sarsa(lambda) and friends, policy files
add_subdirectory(controllers)  # mdp_controllers: bang-bang, proportional, commercial, fuzzy
add_subdirectory(dp)           # mdp_dp: dynamic programming on a grid (the `optimal` yardstick)

add_library(mdp_plugins_all all.cpp)
target_include_directories(mdp_plugins_all PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_plugins_all PUBLIC mdp_core mdp_classic mdp_cabin mdp_rl mdp_controllers mdp_dp mdp_optim)
