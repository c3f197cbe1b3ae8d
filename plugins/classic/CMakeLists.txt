# mdp_classic: Mountain Car, the constant per-step reward and an energy-pumping law (textbook problems).
mdp_add_module(NAME mdp_classic EXPORT_NAME classic SOURCES src/mountain_car.cpp src/energy_pumping.cpp PUBLIC_DEPS mdp_core)
