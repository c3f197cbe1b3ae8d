#include "plot.hpp"

#include <cstdlib>

#include <fmt/format.h>

#include "mdp/io.hpp"

namespace mdp::app {

std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

bool render_plot(const std::filesystem::path& dir, const std::string& name, const std::string& body, int width,
                 int height) {
  const std::string style =
      "set encoding utf8\nset grid lc rgb '#dddddd'\nset key outside right top box opaque\n"
      "set border lw 1.2\nset style line 100 lc rgb '#888888'\n";
  std::string script;
  script += fmt::format("# gnuplot script written by mdp; run: cd {} && gnuplot {}.gp\n", dir.string(), name);
  script += fmt::format("set terminal pngcairo size {},{} enhanced font 'DejaVu Sans,11'\nset output '{}.png'\n", width,
                        height, name);
  script += style + body + "\nunset output\n";
  script += fmt::format("set terminal svg size {},{} dynamic enhanced font 'DejaVu Sans,11'\nset output '{}.svg'\n",
                        width, height, name);
  script += style + body + "\nunset output\n";
  write_atomic(dir / (name + ".gp"), script);
  const std::string cmd = fmt::format("cd '{}' && gnuplot '{}.gp' > '{}.gnuplot.log' 2>&1", dir.string(), name, name);
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "warning: gnuplot could not render {}/{}.png (see {}.gnuplot.log); the script is kept\n",
               dir.string(), name, name);
    return false;
  }
  std::error_code ec;
  std::filesystem::remove(dir / (name + ".gnuplot.log"), ec);
  return true;
}

}  // namespace mdp::app
