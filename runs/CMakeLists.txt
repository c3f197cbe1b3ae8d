# mdp_runs: what the front ends share (the `mdp` program and the Python package): training into a
# folder (train_to_dir) and the report writers (table, JSON, per-scenario CSV).
mdp_add_module(NAME mdp_runs EXPORT_NAME runs SOURCES src/train.cpp src/report.cpp
  PUBLIC_DEPS mdp_core nlohmann_json::nlohmann_json)
