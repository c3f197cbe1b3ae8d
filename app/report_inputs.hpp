#pragma once
// What `mdp compare` leaves in its folder for report.html beyond its tables (issue 30), and the
// one call its output stage makes: the inputs, run.json, then the page from the folder's files.
#include "app.hpp"

namespace mdp::app {

struct ComparePlan;

/// test_scenarios.csv (scenario and start state: the per-scenario view's x axes), parameters.json
/// (each tuned controller's parameters as declared: name, value, min, max), run.json (its timings
/// copied from results.json), then report.html.
void write_compare_report(const Context& ctx, const ComparePlan& plan);

}  // namespace mdp::app
