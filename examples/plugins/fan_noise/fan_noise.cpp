// A reward plugin living outside the tree: any base reward (the cabin's comfort-energy reward in
// fan-noise.yaml) plus a fan-noise penalty, as the paper's discussion proposes:
//   r = r_base - weight * (v / v_ref)^exponent        (v: the action dimension named by `flow`)
#include <cmath>
#include <memory>

#include "mdp/registry.hpp"

namespace {

class FanNoise final : public mdp::Reward {
 public:
  FanNoise(std::unique_ptr<mdp::Reward> base, std::size_t flow, double weight, double ref, double exponent, double vmax)
      : base_(std::move(base)),
        nbase_(base_->term_names().size()),
        flow_(flow),
        weight_(weight),
        ref_(ref),
        exponent_(exponent),
        vmax_(vmax) {}
  std::vector<std::string> term_names() const override {
    auto t = base_->term_names();
    t.push_back("fan_noise");
    return t;
  }
  std::vector<std::string> info_names() const override { return base_->info_names(); }
  double evaluate(std::span<const double> x, std::span<const double> a, std::span<const double> xn,
                  std::span<const double> step_info, std::span<double> terms, std::span<double> info) const override {
    const double r = base_->evaluate(x, a, xn, step_info, terms.first(nbase_), info);
    const double noise = -penalty(a[flow_]);
    terms[nbase_] = noise;
    return r + noise;
  }
  double worst() const override { return base_->worst() - penalty(vmax_); }

 private:
  double penalty(double v) const { return weight_ * std::pow(std::fabs(v) / ref_, exponent_); }
  std::unique_ptr<mdp::Reward> base_;
  std::size_t nbase_, flow_;
  double weight_, ref_, exponent_, vmax_;
};

}  // namespace

extern "C" void mdp_register_plugins(mdp::Registry& registry) {
  registry.add_reward("fan-noise", "a base reward plus a fan-noise penalty (out-of-tree example plugin)",
                      [&registry](const mdp::BuildContext& ctx, const mdp::ConfigNode& node) {
                        auto base = registry.make_reward(ctx, node.child("base"));
                        const auto flow = ctx.actions.find_dim(node.string("flow", "v_i"));
                        if (!flow) node.fail("flow", "is not an action dimension");
                        double vmax = 0;
                        for (double v : ctx.actions.dim(*flow).values) vmax = std::fmax(vmax, std::fabs(v));
                        const double weight = node.number("weight", 0.1, mdp::Range::at_least(0));
                        const double ref = node.number("reference_flow", 100.0, mdp::Range::positive());
                        const double exponent = node.number("exponent", 2.0, mdp::Range{0.0, 8.0});
                        return std::make_unique<FanNoise>(std::move(base), *flow, weight, ref, exponent, vmax);
                      });
}
