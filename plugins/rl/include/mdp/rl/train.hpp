#pragma once
// train_to_dir is generic over solvers and lives in the runs library (mdp/runs/train.hpp); these
// names stay for code that knew them here.
#include "mdp/runs/train.hpp"

namespace mdp::rl {
using runs::train_to_dir;
using runs::TrainOptions;
}  // namespace mdp::rl
