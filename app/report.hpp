#pragma once
// The report writers live in the runs library (mdp/runs/report.hpp), which the Python package links
// too; the front end's code names them as before.
#include "mdp/runs/report.hpp"

namespace mdp::app {
using runs::figure_unit;
using runs::report_csv;
using runs::report_figures;
using runs::report_json;
using runs::report_table;
using runs::scenarios_crc32;
using runs::write_json;
}  // namespace mdp::app
