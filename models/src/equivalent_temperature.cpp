#include "mdp/models/equivalent_temperature.hpp"

#include <string>

#include "mdp/error.hpp"

namespace mdp::models {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw Error(std::string("EquivalentTemperatureModel: ") + what);
}
}  // namespace

void EquivalentTemperatureModel::validate() const {
  require(std::isfinite(clothing_clo) && clothing_clo >= 0.0, "clothing_clo must be finite and >= 0");
  require(std::isfinite(flow_to_air_speed) && flow_to_air_speed >= 0.0, "flow_to_air_speed must be finite and >= 0");
  require(std::isfinite(threshold) && threshold >= 0.0, "threshold must be finite and >= 0");
  require(std::isfinite(skin_temperature), "skin_temperature must be finite");
}

void EquivalentTemperatureModel::evaluate(std::span<const double> t_air, std::span<const double> t_radiant,
                                          std::span<const double> vent_flow_lps, std::span<double> out) const {
  const std::size_t n = out.size();
  require(t_air.size() == n && t_radiant.size() == n && vent_flow_lps.size() == n,
          "evaluate: spans must have equal sizes");
  for (std::size_t i = 0; i < n; ++i) out[i] = (*this)(t_air[i], t_radiant[i], vent_flow_lps[i]);
}

}  // namespace mdp::models
