// The "nlopt-tune" solver: tuning a hand-coded controller, on the same footing as learning solvers.
#include <fmt/format.h>

#include "mdp/controller_spec.hpp"
#include "mdp/optim/register.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/problem.hpp"

namespace mdp::optim {
namespace {

class TuneSolver final : public Solver {
 public:
  TuneSolver(const Problem& p, const ConfigNode& node) {
    controller_ = node.string("controller");
    const auto names = p.controller_names();
    if (std::find(names.begin(), names.end(), controller_) == names.end())
      node.fail("controller", fmt::format("'{}' is not a controller of this problem (controllers: {})", controller_,
                                          fmt::join(names, ", ")));
    if (p.make_named_controller(controller_)->parameters().empty())
      node.fail("controller", fmt::format("controller '{}' has no tunable parameters", controller_));
    auto algos = algorithm_names();
    algos.push_back("none");
    o_.global = node.choice("algorithm", algos, o_.global);
    o_.local = node.choice("local", algos, o_.local);
    if (o_.global != "none" && o_.global.rfind("GN_", 0) != 0)
      node.fail("algorithm", "expected a global (GN_*) algorithm or none");
    if (o_.local != "none" && o_.local.rfind("LN_", 0) != 0)
      node.fail("local", "expected a local (LN_*) algorithm or none");
    if (o_.global == "none" && o_.local == "none") node.fail("local", "algorithm and local cannot both be none");
    o_.max_evals = node.integer("max_evals", o_.max_evals, Range{1, 1e9});
    max_seconds_ = node.number("max_seconds", 0.0, Range::at_least(0));
    o_.global_share = node.number("global_share", o_.global_share, Range::unit());
    o_.local_step = node.number("local_step", o_.local_step, Range{1e-6, 1});
    o_.train_scenarios = node.integer("train_scenarios", 0, Range{0, 1e9});
    o_.fixed = node.strings("fixed", {});
  }

  ParameterSet parameters() const override {
    ParameterSet s;
    s.add({"max_evals", static_cast<double>(o_.max_evals), 1, 1e9, true, "objective evaluations in all"});
    s.add({"max_seconds", max_seconds_, 0, 1e9, false, "wall-clock budget (0: none)"});
    s.add({"global_share", o_.global_share, 0, 1, false, "share of the evaluations for the global stage"});
    s.add({"local_step", o_.local_step, 1e-6, 1, false, "initial local step, fraction of each range"});
    return s;
  }

  SolveResult solve(const Problem& p, const SolveOptions& so, const SolveHooks& hooks) override {
    auto o = o_;
    o.seed = so.seed;
    o.threads = so.threads;
    o.stop = hooks.stop.with_time_limit(max_seconds_);
    if (hooks.progress)
      o.progress = [&](long done, long total, double best) {
        hooks.progress(done, total, fmt::format("best {:.6g}", best));
      };
    const auto r = tune_controller(p, controller_, o);
    SolveResult out;
    out.policy = p.make_named_controller(controller_);
    out.policy->set_parameters(r.best.values());
    out.status = r.status;
    out.episodes = r.evals;
    out.env_steps = r.env_steps;
    out.seconds = r.seconds;
    if (!so.out_dir.empty()) {
      std::filesystem::create_directories(so.out_dir);
      out.policy_file = so.out_dir / "policy.yaml";  // load with --controller NAME@DIR/policy.yaml
      write_tuned_file(out.policy_file, r, o);
    }
    return out;
  }

 private:
  std::string controller_;
  TuneOptions o_;
  double max_seconds_ = 0.0;  ///< the solver section's wall-clock budget (0: none)
};

}  // namespace

void register_plugins(Registry& r) {
  r.add_solver("nlopt-tune",
               "NLopt tuning of a named controller's parameters on the training scenarios (controller: NAME)",
               [](const Problem& p, const ConfigNode& n) { return std::make_unique<TuneSolver>(p, n); });
}

}  // namespace mdp::optim
