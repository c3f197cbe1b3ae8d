#include "obs_writer.hpp"

#include <algorithm>

namespace mdp::python {

std::size_t observation_size(const Problem& p) {
  return p.observation().declared ? p.observation().size() : p.state_space().size() + p.signals().size();
}

std::vector<std::string> observation_names(const Problem& p) {
  if (p.observation().declared) return p.observation().names();
  auto n = p.state_space().names();
  n.insert(n.end(), p.signals().names().begin(), p.signals().names().end());
  return n;
}

std::vector<double> observation_low(const Problem& p) {
  std::vector<double> v;
  if (p.observation().declared)
    for (const auto& c : p.observation().components) v.push_back(c.min);
  else {
    for (const auto& d : p.state_space().dims()) v.push_back(d.min);
    for (std::size_t k = 0; k < p.signals().size(); ++k) v.push_back(p.signals().min(k));
  }
  return v;
}

std::vector<double> observation_high(const Problem& p) {
  std::vector<double> v;
  if (p.observation().declared)
    for (const auto& c : p.observation().components) v.push_back(c.max);
  else {
    for (const auto& d : p.state_space().dims()) v.push_back(d.max);
    for (std::size_t k = 0; k < p.signals().size(); ++k) v.push_back(p.signals().max(k));
  }
  return v;
}

ObsWriter::ObsWriter(const Problem& p) : p_(&p), low_(observation_low(p)), high_(observation_high(p)) {
  if (p.observation().declared) map_ = ObservationMap(p.observation());
}

void ObsWriter::write(Episode& ep, std::span<double> out) {
  const Observation o = p_->observation().declared && p_->observation().needs_sensors()
                            ? p_->observe(ep)
                            : Observation{ep.x, ep.sensors, ep.action, ep.t, ep.signals};
  write(o, out);
}

void ObsWriter::write(const Observation& o, std::span<double> out) {
  if (p_->observation().declared) {
    map_.compute(o, out);
  } else {  // the state, then the signals
    std::copy(o.state.begin(), o.state.end(), out.begin());
    std::copy(o.signals.begin(), o.signals.end(), out.begin() + static_cast<std::ptrdiff_t>(o.state.size()));
  }
  for (std::size_t d = 0; d < out.size(); ++d) out[d] = std::clamp(out[d], low_[d], high_[d]);
}

}  // namespace mdp::python
