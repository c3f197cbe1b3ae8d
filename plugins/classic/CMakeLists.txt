# mdp_classic: Mountain Car and the constant per-step reward (textbook problems).
mdp_add_module(NAME mdp_classic EXPORT_NAME classic SOURCES src/mountain_car.cpp PUBLIC_DEPS mdp_core)
