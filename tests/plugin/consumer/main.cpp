// Loads a problem with the installed package's plugins and prints what the registry holds.
#include <cstdio>

#include "mdp/cabin/register.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/tile_coder.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  mdp::Registry registry;
  mdp::register_all_plugins(registry);
  const auto problem = mdp::Problem::load(argv[1], registry);
  for (const auto& [kind, names] : registry.catalogue())
    for (const auto& [name, description] : names) std::printf("%s %s\n", kind.c_str(), name.c_str());
  std::printf("problem %s solver %s\n", problem->name().c_str(), problem->solver_type().c_str());
  return 0;
}
