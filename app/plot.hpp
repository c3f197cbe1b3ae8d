#pragma once
// Plots for papers: data files plus a gnuplot script per figure, rendered to PNG and SVG.
// The script and data stay beside the images, so a user can restyle and re-render them.
#include <filesystem>
#include <string>

namespace mdp::app {

/// Writes DIR/NAME.gp and renders DIR/NAME.png and DIR/NAME.svg with gnuplot. `body` is gnuplot
/// commands after the terminal is set (titles, labels, plot ...); data files are read relative to
/// DIR. Returns false (with a warning) when gnuplot is missing or fails; the script is kept.
bool render_plot(const std::filesystem::path& dir, const std::string& name, const std::string& body, int width = 1000,
                 int height = 640);

/// Quotes a string for a gnuplot script.
std::string gp_quote(const std::string& s);

}  // namespace mdp::app
