# mdp_controllers: the hand-coded HVAC laws (bang-bang, proportional, commercial, fuzzy).
mdp_add_module(NAME mdp_controllers EXPORT_NAME controllers
  SOURCES register.cpp hvac_io.cpp laws.cpp fuzzy.cpp fuzzy_engine.cpp zoned.cpp supervisor.cpp
  PUBLIC_DEPS mdp_core PRIVATE_DEPS PkgConfig::FUZZYLITE)
