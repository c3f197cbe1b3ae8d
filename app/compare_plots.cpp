// Stage 4 of `mdp compare`, its plots: the learning curve (the panels the report spec names, the
// solver's own schedule events marked) and the trajectory plots the report spec declares.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "plot.hpp"

namespace mdp::app {
namespace {

/// plots/learning_curve.dat: per curve row, each panel's seeds, mean and mean ± 1.96 sd over seeds.
std::string curve_data(const std::vector<const LearningCurve*>& curves, const std::vector<ReportFigure>& panels) {
  std::string dat = "# episode";
  for (const auto& p : panels) {
    const auto col = p.figure + "_mean";
    for (std::size_t k = 0; k < curves.size(); ++k) dat += fmt::format(" {}_seed{}", col, k + 1);
    dat += fmt::format(" {}_mean {}_lo {}_hi", col, col, col);
  }
  dat += "\n";
  const auto& c0 = *curves.front();
  for (std::size_t r = 0; r < c0.size(); ++r) {
    dat += fmt::format("{}", c0.episode(r));
    for (const auto& p : panels) {
      std::vector<double> v;
      for (const auto* c : curves)
        if (r < c->size()) v.push_back(c->value(r, static_cast<std::size_t>(c->column(p.figure + "_mean"))));
      for (double x : v) dat += fmt::format(" {}", x);
      const auto a = aggregate(v);
      dat += fmt::format(" {} {} {}", a.mean, a.mean - 1.96 * a.stddev, a.mean + 1.96 * a.stddev);
    }
    dat += "\n";
  }
  return dat;
}

/// The learning curves the solvers of `l`'s trainings returned (RunOutputs::logs), one per seed.
std::vector<const LearningCurve*> curves_of(const LearnerEntry& l, const RunOutputs& run) {
  std::vector<const LearningCurve*> curves;
  for (const auto& d : l.dirs) curves.push_back(&run.training(d).log.curve);
  return curves;
}

/// The problem's solver's curve (its seeds, mean and band), rl@tuned's mean beside. A solver that
/// reports no curve (its log is empty) gets no plot, said on the terminal.
void learning_curve(const ComparePlan& plan, const RunOutputs& run, const std::filesystem::path& plots) {
  if (plan.learners.empty()) return;  // (a problem without a solver: controllers only)
  const auto& rl = plan.learners.front();
  const auto& panels = plan.problem->report().learning_curve;
  const auto curves = curves_of(rl, run);
  const auto& c0 = *curves.front();
  if (c0.empty()) {
    fmt::print(stderr, "compare: no learning-curve plot: solver '{}' reported no learning curve\n",
               rl.problem->solver_type());
    return;
  }
  for (const auto& p : panels)
    if (c0.column(p.figure + "_mean") < 0)
      throw Error(fmt::format("report.learning_curve: no column {}_mean in the learning curve of solver '{}' ({})",
                              p.figure, rl.problem->solver_type(), rl.dirs.front().string()));
  write_atomic(plots / "learning_curve.dat", curve_data(curves, panels));
  // The solver's schedule events, each where it takes effect, when the curve spans it.
  std::string marks;
  const auto first = static_cast<double>(c0.episode(0)), last = static_cast<double>(c0.episode(c0.size() - 1));
  int n = 0;
  for (const auto& e : rl.schedule) {
    const auto at = static_cast<double>(e.episode);
    if (at < first || at > last) continue;
    ++n;
    marks += fmt::format(
        "set arrow {0} from {1}, graph 0 to {1}, graph 1 nohead dt 2 lc rgb '#aa0000'\n"
        "set label {0} {2} at {1}, graph 0.92 offset 0.5,0 tc rgb '#aa0000'\n",
        n, at, gp_quote(e.label));
  }
  // The tuned learner's mean curve beside (its own file: its evaluations may fall on other episodes).
  std::vector<const LearningCurve*> tuned;
  for (const auto& l : plan.learners)
    if (l.source == LearnerEntry::Source::tuned)
      for (const auto* c : curves_of(l, run)) tuned.push_back(c);
  if (!tuned.empty()) write_atomic(plots / "learning_curve_tuned.dat", curve_data(tuned, panels));
  const int tseeds = static_cast<int>(tuned.size());
  const int seeds = static_cast<int>(curves.size());
  std::string body = fmt::format(
      "set multiplot layout {},1 title {}\n", panels.size(),
      gp_quote(fmt::format("{} learning curve on the test scenarios ({} seeds)", rl.problem->solver_type(), seeds)));
  const int per = seeds + 3;
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const int base = 2 + static_cast<int>(pi) * per;
    body += fmt::format("set xlabel 'episode'\nset ylabel {}\n", gp_quote(panels[pi].label)) + marks;
    body +=
        fmt::format("plot 'learning_curve.dat' using 1:{}:{} with filledcurves lc rgb '#c6dbef' title 'mean ± 1.96 sd'",
                    base + seeds + 1, base + seeds + 2);
    for (int k = 0; k < seeds; ++k)
      body +=
          fmt::format(", '' using 1:{} with lines lw 1 lc rgb '#9ecae1' dt {} title 'seed {}'", base + k, k + 2, k + 1);
    body += fmt::format(", '' using 1:{} with lines lw 2.5 lc rgb '#08519c' title 'mean'", base + seeds);
    if (tseeds > 0)
      body += fmt::format(
          ", 'learning_curve_tuned.dat' using 1:{} with lines lw 2.5 lc rgb '#e6550d' title "
          "'rl@tuned (mean of {} seeds)' noenhanced",
          2 + static_cast<int>(pi) * (tseeds + 3) + tseeds, tseeds);
    body += "\n";
    body += "unset arrow\nunset label\n";
  }
  body += "unset multiplot\n";
  render_plot(plots, "learning_curve", body, 1000, 300 * static_cast<int>(panels.size()) + 80);
}

/// Reads a trajectory's signal out of an episode after each step.
std::function<double(const Episode&)> signal_reader(const Problem& p, const std::string& signal) {
  auto in = [&](const std::vector<std::string>& names) -> long {
    const auto it = std::find(names.begin(), names.end(), signal);
    return it == names.end() ? -1 : it - names.begin();
  };
  std::vector<std::string> terms;
  for (const auto& t : p.term_names()) terms.push_back("r_" + t);
  if (signal == "reward") return [](const Episode& ep) { return ep.reward; };
  if (const auto i = in(p.state_space().names()); i >= 0) return [i](const Episode& ep) { return ep.x[i]; };
  if (const auto i = in(p.actions().names()); i >= 0) return [i](const Episode& ep) { return ep.action[i]; };
  if (const auto i = in(p.info_names()); i >= 0) return [i](const Episode& ep) { return ep.info[i]; };
  if (const auto i = in(p.reward_info_names()); i >= 0) return [i](const Episode& ep) { return ep.reward_info[i]; };
  if (const auto i = in(terms); i >= 0) return [i](const Episode& ep) { return ep.terms[i]; };
  throw Error(fmt::format("no signal '{}' to plot", signal));  // (the report spec checked it at load)
}

struct Trajectory {
  std::string name;
  std::vector<double> t, value;
};

Trajectory trace(const Problem& p, Controller& c, const std::string& name, const TrajectoryPlot& plot,
                 std::span<const double> x0) {
  Trajectory tr{name, {}, {}};
  const auto read = signal_reader(p, plot.signal);
  const double dt = plot.time == TrajectoryPlot::TimeAxis::steps ? 1.0 : p.dt();
  const double unit = plot.time == TrajectoryPlot::TimeAxis::minutes ? 60.0 : 1.0;
  StepObserver obs = [&](const Episode& ep, const StepOutcome&) {
    tr.t.push_back(ep.t * dt / unit);
    tr.value.push_back(read(ep));
  };
  auto ep = p.make_episode(derive_seed(p.solver_seed(), 1'000'000));
  run_episode(p, c, ep, x0, &obs, plot.steps > 0 ? plot.steps : -1);
  return tr;
}

/// "{VAR}" in a title replaced by the start value of state variable VAR.
std::string fill_title(const Problem& p, std::string title, std::span<const double> x0) {
  const auto names = p.state_space().names();
  for (std::size_t i = 0; i < names.size(); ++i)
    for (auto at = title.find("{" + names[i] + "}"); at != std::string::npos; at = title.find("{" + names[i] + "}"))
      title.replace(at, names[i].size() + 2, fmt::format("{:g}", x0[i]));
  return title;
}

/// Who a trajectory plot shows: RL's best seed (its folder), each family's best row (its spec).
struct PlottedRow {
  std::string label, spec;
  std::filesystem::path learned;  ///< a learner's training: its policy (RunOutputs::policy_of)
};
std::vector<PlottedRow> plotted_rows(const ComparePlan& plan, const CompareResults& res) {
  const auto& objective = plan.problem->objective();
  const auto& by = objective.figure;
  std::vector<PlottedRow> who;
  if (!plan.learners.empty()) {
    const auto& rl = plan.learners.front();
    std::size_t best_seed = 0;
    for (std::size_t k = 1; k < rl.dirs.size(); ++k)
      if (objective.better(res.find(fmt::format("rl-seed{}", k + 1))->at(by).mean,
                           res.find(fmt::format("rl-seed{}", best_seed + 1))->at(by).mean))
        best_seed = k;
    who.push_back({fmt::format("rl (seed {})", best_seed + 1), {}, rl.dirs[best_seed]});
  }
  for (const auto& b : family_bests(plan, res)) {
    const EvalSummary* e = b.untuned;
    if (b.tuned && (!e || objective.better(b.tuned->at(by).mean, e->at(by).mean))) e = b.tuned;
    if (!e) continue;
    const auto base = e->controller.substr(0, e->controller.find('@'));
    std::string spec = base;
    for (const auto& t : plan.tunings)
      if (e == b.tuned && t.controller == base) spec = base + "@" + t.file.string();
    who.push_back({e->controller, spec, {}});
  }
  return who;
}

void trajectory_plot(const ComparePlan& plan, const RunOutputs& run, const CompareResults& res,
                     const TrajectoryPlot& plot, const std::filesystem::path& plots) {
  const auto& P = *plan.problem;
  const std::vector<double> x0 = plot.start.empty() ? P.test_scenarios().front() : plot.start;
  std::vector<Trajectory> trs;
  for (const auto& r : plotted_rows(plan, res)) {
    auto c = r.learned.empty() ? make_controller(P, r.spec) : run.policy_of(P, r.learned);
    trs.push_back(trace(P, *c.controller, r.label, plot, x0));
  }
  if (run.oracle) trs.push_back(trace(P, *run.oracle->controller, "optimal (DP)", plot, x0));
  const char* axis = plot.time == TrajectoryPlot::TimeAxis::steps     ? "steps"
                     : plot.time == TrajectoryPlot::TimeAxis::minutes ? "minutes"
                                                                      : "seconds";
  std::string dat = fmt::format("# {}", axis);
  for (const auto& t : trs) dat += " " + gp_quote(t.name);
  dat += "\n";
  const auto longest = std::max_element(trs.begin(), trs.end(), [](const Trajectory& a, const Trajectory& b) {
    return a.t.size() < b.t.size();  // episodes that reach a goal end early
  });
  for (std::size_t i = 0; i < longest->t.size(); ++i) {
    dat += fmt::format("{}", longest->t[i]);
    for (const auto& t : trs) dat += fmt::format(" {}", i < t.value.size() ? t.value[i] : std::nan(""));
    dat += "\n";
  }
  write_atomic(plots / (plot.name + ".dat"), dat);
  const char* xlabel = plot.time == TrajectoryPlot::TimeAxis::steps     ? "step"
                       : plot.time == TrajectoryPlot::TimeAxis::minutes ? "time (min)"
                                                                        : "time (s)";
  std::string body = fmt::format("set title {}\nset xlabel '{}'\nset ylabel {}\n",
                                 gp_quote(fill_title(P, plot.title, x0)), xlabel, gp_quote(plot.label));
  if (plot.band)
    body += fmt::format(
        "set object 1 rect from graph 0, first {} to graph 1, first {} fc rgb '#d9f0d3' fs solid 0.6 noborder "
        "behind\n",
        (*plot.band)[0], (*plot.band)[1]);
  body += "plot ";
  for (std::size_t k = 0; k < trs.size(); ++k)
    body += fmt::format("{}'{}.dat' using 1:{} with lines lw {} title {} noenhanced", k ? ", " : "", plot.name, k + 2,
                        k == 0 ? 2.5 : 1.5, gp_quote(trs[k].name));
  body += "\n";
  render_plot(plots, plot.name, body);
}

/// The rows a profile plot shows: learners, the oracle, imported rows and each family's best.
std::vector<std::size_t> profiled_rows(const ComparePlan& plan, const CompareResults& res) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const auto k = res.info[i].kind;
    if (k == RowKind::learned_mean || k == RowKind::oracle || k == RowKind::reference || k == RowKind::imported)
      rows.push_back(i);
  }
  const auto& objective = plan.problem->objective();
  const auto& by = objective.figure;
  for (const auto& b : family_bests(plan, res)) {
    const EvalSummary* e = b.tuned && (!b.untuned || !objective.better(b.untuned->at(by).mean, b.tuned->at(by).mean))
                               ? b.tuned
                               : b.untuned;
    if (e) rows.push_back(static_cast<std::size_t>(e - res.rows.data()));
  }
  return rows;
}

/// plots/profiles: per row, the fraction of (seed, scenario) runs scoring above tau, with its band.
void profiles_plot(const ComparePlan& plan, const CompareResults& res, const CompareStatistics& st,
                   const std::filesystem::path& plots) {
  if (!st.normalised) return;  // (a profile needs the normalised score, so the oracle)
  const auto rows = profiled_rows(plan, res);
  std::string dat = "# tau";
  for (auto i : rows) dat += fmt::format(" {0}:fraction {0}:lo {0}:hi", res.rows[i].controller);
  dat += "\n";
  for (std::size_t t = 0; t < st.taus.size(); ++t) {
    dat += fmt::format("{}", st.taus[t]);
    for (auto i : rows) {
      const auto& f = st.rows[i].profile.fraction[t];
      dat += fmt::format(" {} {} {}", f.estimate, f.lo, f.hi);
    }
    dat += "\n";
  }
  write_atomic(plots / "profiles.dat", dat);
  std::string body = fmt::format(
      "set title {}\nset xlabel 'normalised score τ'\nset ylabel 'fraction of runs with score > τ'\n"
      "set yrange [0:1.02]\nset key outside right\nset style fill transparent solid 0.18 noborder\nplot ",
      gp_quote(fmt::format("Performance profiles over seeds × {} test scenarios (bands: 95 % stratified bootstrap)",
                           res.rows.front().scenarios.size())));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t c = 2 + 3 * k;
    body += fmt::format(
        "{0}'profiles.dat' using 1:{1}:{2} with filledcurves lc {3} notitle, "
        "'' using 1:{4} with lines lw {5} lc {3} title {6} noenhanced",
        k ? ", " : "", c + 1, c + 2, k + 1, c, k == 0 ? 2.5 : 1.5, gp_quote(res.rows[rows[k]].controller));
  }
  render_plot(plots, "profiles", body + "\n", 1100, 640);
}

}  // namespace

void write_plots(const ComparePlan& plan, const RunOutputs& run, const CompareResults& results,
                 const CompareStatistics& st) {
  const auto plots = plan.options.out / "plots";
  std::filesystem::create_directories(plots);
  learning_curve(plan, run, plots);
  profiles_plot(plan, results, st, plots);
  for (const auto& t : plan.problem->report().trajectories) trajectory_plot(plan, run, results, t, plots);
}

}  // namespace mdp::app
