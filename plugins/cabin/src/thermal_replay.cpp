// Replays a logged run through the thermal network: the exact zero-order-hold step for the
// logged flows and interval, whatever their values. A logger's inputs repeat (its resolution, a
// uniform sampling), so each distinct (interval, flows) discretisation is computed once and kept.
#include <map>
#include <memory>
#include <vector>

#include "mdp/cabin/thermal_transition.hpp"

namespace mdp::cabin {
namespace {

class ThermalReplay final : public Replay {
 public:
  explicit ThermalReplay(const ThermalNetworkTransition& t) : t_(t) { key_.reserve(1 + t.binding().ports.size()); }

  void advance(std::span<const double> x, std::span<const double> inputs, double duration,
               std::span<double> x_next) override {
    const BoundNetwork& b = t_.binding();
    const std::size_t np = b.ports.size(), nb = b.boundary.size(), n = b.dynamic_state.size();
    key_.assign(1, duration);
    for (const auto& p : b.ports) key_.push_back(inputs[p.flow_dim]);
    auto it = cache_.find(key_);
    if (it == cache_.end()) {
      const std::vector<std::vector<double>> flows{std::vector<double>(key_.begin() + 1, key_.end())};
      it = cache_.emplace(key_, models::ZohStepper(t_.network(), duration, flows)).first;
    }
    double tb[ThermalNetworkTransition::kMaxBoundary], vent[ThermalNetworkTransition::kMaxPorts];
    double xd[ThermalNetworkTransition::kMaxDynamic], xn[ThermalNetworkTransition::kMaxDynamic];
    for (std::size_t j = 0; j < nb; ++j) tb[j] = b.boundary[j].at(x.data());
    for (std::size_t p = 0; p < np; ++p) vent[p] = inputs[b.ports[p].vent_dim];
    for (std::size_t i = 0; i < n; ++i) xd[i] = x[b.dynamic_state[i]];
    it->second.step(0, xd, tb, vent, xn);
    std::copy(x.begin(), x.end(), x_next.begin());
    for (std::size_t i = 0; i < n; ++i) x_next[b.dynamic_state[i]] = xn[i];
  }

 private:
  const ThermalNetworkTransition& t_;
  std::map<std::vector<double>, models::ZohStepper> cache_;  ///< (interval, flows) -> its exact step
  std::vector<double> key_;
};

}  // namespace

std::unique_ptr<Replay> ThermalNetworkTransition::make_replay() const { return std::make_unique<ThermalReplay>(*this); }

}  // namespace mdp::cabin
