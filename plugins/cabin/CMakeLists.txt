# mdp_cabin: the thermal-network transition, the comfort/energy reward and the equivalent-temperature
# sensor (the paper's cabin problem and any RC cabin declared in YAML). Physics lives in mdp_models.
add_library(mdp_cabin
  src/register.cpp
  src/network_yaml.cpp
  src/thermal_transition.cpp
  src/comfort_reward.cpp
  src/et_sensor.cpp
)
target_include_directories(mdp_cabin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_cabin PUBLIC mdp_core mdp_models)
