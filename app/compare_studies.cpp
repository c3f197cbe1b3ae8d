// Stage 4 of `mdp compare`, its studies: sweeps that train more learners beside the main run.
// The experiment's studies (one key swept at short trainings: NAME.json, plots/NAME) and the front
// (--front or experiment.front: learners along one configuration key, two figures against each other).
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "mdp/runs/train.hpp"
#include "mpi_runner.hpp"
#include "plot.hpp"
#include "report.hpp"
#include "sweep.hpp"

namespace mdp::app {

namespace {

// Mean test figure (the objective's) over episodes [E/2, E] of short runs, against the study's values.
void run_study(Context& ctx, const ComparePlan& plan, const ExperimentStudy& study) {
  const auto& o = plan.options;
  const auto& by = plan.problem->objective().figure;
  const long E = o.quick ? study.quick_episodes : study.episodes, every = 100;
  SweepSpec s;
  s.problem_file = o.problem_file;
  s.sets = o.sets;
  put_set(s.sets, fmt::format("solver.episodes={}", E));
  s.grid.push_back(parse_grid(fmt::format("{}={}", study.key, fmt::join(study.values, ","))));
  s.seeds = o.quick ? 2 : o.seeds;
  s.eval_every = every;
  s.threads = plan.threads;
  s.out = o.out / study.name;
  const auto runs = run_sweep(ctx, s);
  if (mpi::rank() != 0) return;  // (under mpirun the sweep trains on every rank; rank 0 writes)
  std::map<std::string, std::vector<double>> per_value;
  for (const auto& r : runs) {
    if (r.diverged) continue;
    const auto c = runs::read_training_log(r.dir).curve;  // (what the core wrote from the solver's log)
    const int col = c.column(by + "_mean");
    if (col < 0) throw Error(fmt::format("{}: the learning curve has no column {}_mean", r.dir.string(), by));
    std::vector<double> v;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.episode(i) >= E / 2 && c.episode(i) <= E) v.push_back(c.value(i, static_cast<std::size_t>(col)));
    per_value[r.settings.at(study.key)].push_back(aggregate(v).mean);
  }
  std::string dat = fmt::format("# {} mean ci95\n", study.name);
  nlohmann::json aj = nlohmann::json::array();
  for (const auto& a : s.grid.front().values) {
    if (per_value[a].empty()) {  // every seed diverged at this value
      aj.push_back({{study.name, std::stod(a)}, {"diverged", true}});
      continue;
    }
    const auto g = aggregate(per_value[a]);
    dat += fmt::format("{} {} {}\n", a, g.mean, g.ci95);
    aj.push_back({{study.name, std::stod(a)}, {by, g.mean}, {"ci95", g.ci95}, {"seeds", per_value[a].size()}});
  }
  const auto plots = o.out / "plots";
  std::filesystem::create_directories(plots);
  write_atomic(plots / (study.name + ".dat"), dat);
  write_json((o.out / (study.name + ".json")).string(), aj);
  std::string ylabel = by == kMeanReward ? "mean reward per step" : by;
  for (const auto& f : plan.problem->report().learning_curve)
    if (f.figure == by) ylabel = f.label;
  render_plot(plots, study.name,
              fmt::format("set title {}\n{}set offsets graph 0.05, graph 0.05, 0, 0\nset xlabel {}\n"
                          "set ylabel {}\nset key off\n"
                          "plot '{}.dat' using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '#08519c'\n",
                          gp_quote(fmt::format("{}: mean test {} over episodes {}–{} ({} seeds, 95 % CI)", study.title,
                                               by == kMeanReward ? "reward" : by, E / 2, E, s.seeds)),
                          study.log_x ? "set logscale x\n" : "", gp_quote(study.label), gp_quote(ylabel), study.name));
}

}  // namespace

void run_studies(Context& ctx, const ComparePlan& plan) {
  for (const auto& s : plan.experiment.studies) run_study(ctx, plan, s);
}

void run_front(Context& ctx, const ComparePlan& plan, const CompareResults& results) {
  auto f = *plan.problem->report().front;
  if (const auto& declared = plan.experiment.front) {  // the experiment's key and values
    f.key = declared->key;
    f.values = declared->values;
  }
  SweepSpec s;
  s.problem_file = plan.options.problem_file;
  s.sets = plan.sets;
  std::string values;
  for (double v : f.values) values += fmt::format("{}{:.6g}", values.empty() ? "" : ",", v);
  s.grid.push_back(parse_grid(f.key + "=" + values));
  s.seeds = 1;
  s.threads = plan.threads;
  s.out = plan.options.out / "front";
  struct Pt {
    double x, y;
    std::string label;
  };
  const auto runs = run_sweep(ctx, s);
  if (mpi::rank() != 0) return;  // (as in the α study)
  std::vector<Pt> learned;
  for (const auto& p : summarise(runs)) {
    if (!p.figures.count(f.x.figure) || !p.figures.count(f.y.figure)) continue;  // every seed diverged
    const double v = std::stod(p.settings.at(f.key));
    learned.push_back({f.x.scale * p.figures.at(f.x.figure).mean, f.y.scale * p.figures.at(f.y.figure).mean,
                       f.log_labels ? fmt::format("10^{{{:.1f}}}", std::log10(v)) : fmt::format("{:g}", v)});
  }
  std::sort(learned.begin(), learned.end(), [](const Pt& a, const Pt& b) { return a.x < b.x; });
  std::string dat = fmt::format("# learned: {} {} label\n", f.x.figure, f.y.figure);
  for (const auto& p : learned) dat += fmt::format("{} {} \"{}\"\n", p.x, p.y, p.label);
  dat += "\n\n# Pareto front (less x, more y)\n";
  double best_y = -INFINITY;
  for (const auto& p : learned)
    if (p.y > best_y) {
      best_y = p.y;
      dat += fmt::format("{} {}\n", p.x, p.y);
    }
  dat += "\n\n# the other rows\n";
  for (std::size_t i = 0; i < results.rows.size(); ++i) {
    const auto kind = results.info[i].kind;
    if (kind == RowKind::learned || kind == RowKind::learned_mean) continue;
    const auto& r = results.rows[i];
    dat += fmt::format("{} {} \"{}\"\n", f.x.scale * r.at(f.x.figure).mean, f.y.scale * r.at(f.y.figure).mean,
                       r.controller);
  }
  const auto plots = plan.options.out / "plots";
  write_atomic(plots / "front.dat", dat);
  render_plot(plots, "front",
              fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n"
                          "plot 'front.dat' index 0 using 1:2 with points pt 7 ps 1.2 lc rgb '#08519c' title {}, "
                          "'' index 0 using 1:2:3 with labels offset 0,1 font ',8' notitle, "
                          "'' index 1 using 1:2 with lines lw 2 lc rgb 'black' title 'Pareto front (RL)', "
                          "'' index 2 using 1:2 with points pt 5 ps 1 lc rgb '#cb181d' title 'hand-coded (untuned, "
                          "@tuned)', '' index 2 using 1:2:3 with labels offset 0,-1 font ',7' tc rgb '#cb181d' "
                          "noenhanced notitle\n",
                          gp_quote(f.title), gp_quote(f.x.label), gp_quote(f.y.label), gp_quote(f.points_title)),
              1100, 750);
}

}  // namespace mdp::app
