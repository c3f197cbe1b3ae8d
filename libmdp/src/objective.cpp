#include "mdp/objective.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "mdp/config.hpp"
#include "mdp/evaluate.hpp"

namespace mdp {

Objective read_objective(const ConfigNode& section, const Problem& problem) {
  Objective o;
  o.figure = section.string("figure", o.figure);
  const auto known = figure_names(problem);
  if (std::find(known.begin(), known.end(), o.figure) == known.end())
    section.fail("figure", fmt::format("unknown figure '{}'{} (mean_reward, return, steps, r_<term> or a metric)",
                                       o.figure, did_you_mean(o.figure, known)));
  o.maximise = section.choice("direction", {"max", "min"}, "max") == "max";
  section.finish();
  return o;
}

}  // namespace mdp
