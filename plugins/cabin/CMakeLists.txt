# mdp_cabin: the thermal-network transition, the comfort/energy reward and the equivalent-temperature
# sensor (the paper's cabin problem and any RC cabin declared in YAML). Physics lives in mdp_models.
mdp_add_module(NAME mdp_cabin EXPORT_NAME cabin
  SOURCES src/register.cpp src/network_yaml.cpp src/thermal_transition.cpp src/thermal_replay.cpp src/comfort_reward.cpp src/et_sensor.cpp src/planning_step.cpp src/ev.cpp src/signal_expression.cpp
  PUBLIC_DEPS mdp_core mdp_models)
# The EV cabin's signal expressions (signal_expression.cpp): Debian's libmuparser-dev (DEB_PACKAGES).
find_package(muparser REQUIRED)
target_link_libraries(mdp_cabin PRIVATE muparser::muparser)
