#include "numeric_csv.hpp"

#include <cstdlib>
#include <sstream>

#include "mdp/io.hpp"

namespace mdp::app {

int NumericCsv::col(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

NumericCsv read_numeric_csv(const std::filesystem::path& file) {
  NumericCsv c;
  std::istringstream in(read_file(file));
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) c.header.push_back(h);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) r.push_back(std::strtod(v.c_str(), nullptr));
    if (r.size() == c.header.size()) c.rows.push_back(r);
  }
  return c;
}

}  // namespace mdp::app
