#include "mdp/controllers/hvac_io.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mdp::controllers {
namespace {

std::size_t find_dim(const ActionSet& a, const ConfigNode& node, const char* key, const char* fallback) {
  const auto name = node.string(key, fallback);
  auto d = a.find_dim(name);
  if (!d)
    node.fail(key, fmt::format("'{}' is not an action dimension (actions: {})", name, fmt::join(a.names(), ", ")));
  return *d;
}

}  // namespace

HvacIo::HvacIo(const Problem& p, const ConfigNode& node, std::vector<StateRole> needs) : actions_(&p.actions()) {
  sensor_name_ = node.string("sensor");
  auto s = p.find_sensor(sensor_name_);
  if (!s)
    node.fail("sensor", fmt::format("'{}' is not a sensor of this problem (sensors: {})", sensor_name_,
                                    fmt::join(p.sensor_names(), ", ")));
  sensor_ = *s;

  const auto& A = p.actions();
  auto an = node.optional_child("actions");
  flow_dim_ = find_dim(A, an, "flow", "v_i");
  vent_dim_ = find_dim(A, an, "vent", "T_i");
  flap_dim_ = find_dim(A, an, "recirculation", "A_r");
  an.finish();
  if (flow_dim_ == vent_dim_ || flow_dim_ == flap_dim_ || vent_dim_ == flap_dim_)
    an.fail("flow, vent and recirculation must name three different action dimensions");

  const std::string rule = node.choice("recirculation", {"min-power", "fresh", "half", "full"}, "min-power");
  rule_ = rule == "min-power" ? Recirculation::min_power
          : rule == "fresh"   ? Recirculation::fresh
          : rule == "half"    ? Recirculation::half
                              : Recirculation::full;
  if (rule_ == Recirculation::min_power) {
    needs.push_back(StateRole::cabin);
    needs.push_back(StateRole::ambient);
  } else {
    const double a_r = rule_ == Recirculation::fresh ? 0.0 : rule_ == Recirculation::half ? 0.5 : 1.0;
    fixed_flap_ = A.nearest_component(flap_dim_, a_r);
  }

  auto sn = node.optional_child("state");
  const char* keys[3] = {"cabin", "ambient", "mass"};
  const char* defaults[3] = {"T_c", "T_amb", "T_m"};
  for (int r = 0; r < 3; ++r) {
    const auto name = sn.string(keys[r], defaults[r]);
    const bool needed = std::find(needs.begin(), needs.end(), static_cast<StateRole>(r)) != needs.end();
    auto i = p.state_space().find(name);
    if (!i && needed)
      sn.fail(keys[r],
              fmt::format("'{}' is not a state variable (state: {}){}", name, fmt::join(p.state_space().names(), ", "),
                          r < 2 ? "; the min-power recirculation rule needs the cabin and ambient temperatures" : ""));
    state_[r] = i.value_or(0);
    if (needed && std::find(bindings_.state.begin(), bindings_.state.end(), name) == bindings_.state.end())
      bindings_.state.push_back(name);
  }
  sn.finish();
  bindings_.sensors = {sensor_name_};
  bindings_.drives = {A.dim(flow_dim_).name, A.dim(vent_dim_).name, A.dim(flap_dim_).name};

  // Extra action dimensions (none in the paper) stay at the initial action's value.
  components_.assign(A.dim_count(), 0);
  const auto init = p.initial_action_index();
  for (std::size_t d = 0; d < A.dim_count(); ++d) components_[d] = A.component(init, d);

  const auto& fv = A.dim(flow_dim_).values;
  const auto& vv = A.dim(vent_dim_).values;
  flow_min_ = *std::min_element(fv.begin(), fv.end());
  flow_max_ = *std::max_element(fv.begin(), fv.end());
  vent_min_ = *std::min_element(vv.begin(), vv.end());
  vent_max_ = *std::max_element(vv.begin(), vv.end());
}

std::size_t HvacIo::action(const Observation& o, double flow, double vent) {
  const auto& A = *actions_;
  const std::size_t fc = A.nearest_component(flow_dim_, flow);
  const std::size_t vc = A.nearest_component(vent_dim_, vent);
  components_[flow_dim_] = fc;
  components_[vent_dim_] = vc;
  if (rule_ == Recirculation::min_power) {
    // Mixing-chamber balance: Q_h = I (T_i - T_c) - (1 - A_r) I (T_amb - T_c). The flow I > 0 scales
    // every candidate alike, so the flap minimising |Q_h| minimises |(T_i - T_c) - (1 - A_r)(T_amb - T_c)|.
    const double t_i = A.dim(vent_dim_).values[vc];
    const double t_c = o.state[state_[0]];
    const double t_amb = o.state[state_[1]];
    const auto& flaps = A.dim(flap_dim_).values;
    std::size_t best = 0;
    double best_q = std::fabs((t_i - t_c) - (1.0 - flaps[0]) * (t_amb - t_c));
    for (std::size_t k = 1; k < flaps.size(); ++k) {
      const double q = std::fabs((t_i - t_c) - (1.0 - flaps[k]) * (t_amb - t_c));
      if (q < best_q || (q == best_q && flaps[k] < flaps[best])) {  // ties: less recirculation
        best = k;
        best_q = q;
      }
    }
    components_[flap_dim_] = best;
  } else {
    components_[flap_dim_] = fixed_flap_;
  }
  return A.compose(components_);
}

}  // namespace mdp::controllers
