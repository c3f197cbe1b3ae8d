#include "mdp/controllers/laws.hpp"

#include <algorithm>
#include <cmath>

namespace mdp::controllers {
namespace {

/// Bang-bang and proportional share the vent rule: the extreme vent temperature towards the target
/// outside the band; inside it, the hold law target + offset + gain (target - T_s).
class BandController : public HvacController {
 protected:
  enum : std::size_t { target, band, fan_high, fan_low, vent_heat, vent_cool, hold_offset, hold_gain, next };

  BandController(const Problem& p, const ConfigNode& node) : HvacController(p, node, {}) {
    const double t = node.number("target", 24.0);
    declare(node, "target", t, t - 4.0, t + 4.0, "set point of the sensor, degC");
    declare(node, "band", 1.0, 0.05, 5.0,
            "half-width of the band around the target where the vent holds (bang-bang: and the fan is low), K");
    declare(node, "fan_high", io_.flow_max(), io_.flow_min(), io_.flow_max(), "fan flow far from the target");
    declare(node, "fan_low", io_.flow_min(), io_.flow_min(), io_.flow_max(), "fan flow at the target");
    declare(node, "vent_heat", io_.vent_max(), io_.vent_min(), io_.vent_max(), "vent temperature when too cold");
    declare(node, "vent_cool", io_.vent_min(), io_.vent_min(), io_.vent_max(), "vent temperature when too hot");
    declare(node, "hold_offset", 0.0, -15.0, 15.0, "hold vent temperature minus target, K");
    declare(node, "hold_gain", 0.0, 0.0, 20.0, "hold vent temperature per K of error, K/K");
  }

  /// Error e = target - T_s (positive: too cold) and the vent temperature for it.
  double vent(double e) const {
    if (e > params_.value(band)) return params_.value(vent_heat);
    if (e < -params_.value(band)) return params_.value(vent_cool);
    return params_.value(target) + params_.value(hold_offset) + params_.value(hold_gain) * e;
  }
};

class BangBang final : public BandController {
 public:
  BangBang(const Problem& p, const ConfigNode& node) : BandController(p, node) {}
  std::size_t act(const Observation& o) override {
    const double e = params_.value(target) - io_.sensor(o);
    const double fan = std::fabs(e) > params_.value(band) ? params_.value(fan_high) : params_.value(fan_low);
    return io_.action(o, fan, vent(e));
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<BangBang>(*this); }
};

/// v = fan_high - (fan_high - fan_low) exp(-|e| / fan_scale): the paper's 100 - 99 exp(-|T_s - 24| / 10).
class Proportional final : public BandController {
 public:
  Proportional(const Problem& p, const ConfigNode& node) : BandController(p, node) {
    scale_ = declare(node, "fan_scale", 10.0, 0.1, 50.0, "e-folding error of the fan curve, K");
  }
  std::size_t act(const Observation& o) override {
    const double e = params_.value(target) - io_.sensor(o);
    const double fan = params_.value(fan_high) - (params_.value(fan_high) - params_.value(fan_low)) *
                                                     std::exp(-std::fabs(e) / params_.value(scale_));
    return io_.action(o, fan, vent(e));
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Proportional>(*this); }

 private:
  std::size_t scale_ = 0;
};

/// Our stand-in for the paper's unpublished commercial specification: an automatic climate-control
/// law with a blower dead band and a slower fan curve than the proportional one (so it always blows
/// less), and a target outlet temperature proportional to the error with ambient compensation.
class Commercial final : public HvacController {
 public:
  enum : std::size_t { target, dead_band, fan_high, fan_low, fan_scale, vent_gain, ambient_gain, vent_max, vent_min };
  Commercial(const Problem& p, const ConfigNode& node) : HvacController(p, node, {StateRole::ambient}) {
    const double t = node.number("target", 24.0);
    declare(node, "target", t, t - 4.0, t + 4.0, "set point of the sensor, degC");
    declare(node, "dead_band", 1.0, 0.0, 5.0, "error below which the fan stays at fan_low, K");
    declare(node, "fan_high", io_.flow_max(), io_.flow_min(), io_.flow_max(), "fan flow the curve tends to");
    declare(node, "fan_low", io_.flow_min(), io_.flow_min(), io_.flow_max(), "fan flow inside the dead band");
    declare(node, "fan_scale", 20.0, 0.1, 60.0, "e-folding error of the fan curve beyond the dead band, K");
    declare(node, "vent_gain", 4.0, 0.0, 30.0, "outlet temperature per K of error, K/K");
    declare(node, "ambient_gain", 0.3, 0.0, 3.0, "outlet temperature per K of (target - ambient), K/K");
    declare(node, "vent_max", io_.vent_max(), io_.vent_min(), io_.vent_max(), "highest outlet temperature");
    declare(node, "vent_min", io_.vent_min(), io_.vent_min(), io_.vent_max(), "lowest outlet temperature");
  }
  std::size_t act(const Observation& o) override {
    const double e = params_.value(target) - io_.sensor(o);
    const double over = std::max(0.0, std::fabs(e) - params_.value(dead_band));
    const double fan = params_.value(fan_low) + (params_.value(fan_high) - params_.value(fan_low)) *
                                                    (1.0 - std::exp(-over / params_.value(fan_scale)));
    double vent = params_.value(target) + params_.value(vent_gain) * e +
                  params_.value(ambient_gain) * (params_.value(target) - io_.state(o, StateRole::ambient));
    vent = std::min(std::max(vent, params_.value(vent_min)),
                    params_.value(vent_max));  // not std::clamp: min may exceed max
    return io_.action(o, fan, vent);
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Commercial>(*this); }
};

}  // namespace

std::unique_ptr<Controller> make_bang_bang(const Problem& p, const ConfigNode& n) {
  return std::make_unique<BangBang>(p, n);
}
std::unique_ptr<Controller> make_proportional(const Problem& p, const ConfigNode& n) {
  return std::make_unique<Proportional>(p, n);
}
std::unique_ptr<Controller> make_commercial(const Problem& p, const ConfigNode& n) {
  return std::make_unique<Commercial>(p, n);
}

}  // namespace mdp::controllers
