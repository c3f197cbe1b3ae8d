#include "compare_solvers.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/runs/train.hpp"
#include "plot.hpp"

namespace mdp::app {
namespace {

double clock_seconds(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json count(double v) {
  return v >= 0 ? nlohmann::json(static_cast<long long>(std::llround(v))) : nlohmann::json(nullptr);
}

std::string cell(double v, const char* f = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("—");
}
std::string cell_count(double v) {  // 12,000,000
  if (!(v >= 0)) return "—";
  std::string digits = fmt::format("{:.0f}", v), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

double figure_or_nan(const EvalSummary* s, const std::string& f) {
  if (!s) return std::nan("");
  for (std::size_t i = 0; i < s->figure_names.size(); ++i)
    if (s->figure_names[i] == f) return s->aggregates[i].mean;
  return std::nan("");
}

}  // namespace

double thread_cpu_seconds() { return clock_seconds(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu_seconds() { return clock_seconds(CLOCK_PROCESS_CPUTIME_ID); }

nlohmann::json cost_json(const RunCost& c) {
  return {{"wall_seconds", num(c.wall_seconds)},
          {"cpu_seconds", num(c.cpu_seconds)},
          {"env_steps", count(c.env_steps)},
          {"episodes", count(c.episodes)},
          {"evaluations", count(c.evaluations)}};
}

void write_cost(const std::filesystem::path& file, const RunCost& c) {
  write_atomic(file, cost_json(c).dump(2) + "\n");
}

RunCost read_cost(const std::filesystem::path& file) {
  RunCost c;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return c;
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return c;
  auto get = [&](const char* k, double& v) {
    if (j.contains(k) && j[k].is_number()) v = j[k].get<double>();
  };
  get("wall_seconds", c.wall_seconds);
  get("cpu_seconds", c.cpu_seconds);
  get("env_steps", c.env_steps);
  get("episodes", c.episodes);
  get("evaluations", c.evaluations);
  return c;
}

TrainRecord read_training(const TrainingLog& log, const RunCost& saved, const std::string& figure) {
  TrainRecord t;
  const auto& curve = log.curve;
  const int cr = curve.column(figure + "_mean");
  if (cr < 0) return t;
  const auto& timing = log.timing;
  t.measured = !timing.empty();
  t.total = saved;
  if (t.measured) {
    const auto& last = timing.back();
    t.total.episodes = static_cast<double>(last.episode);
    t.total.env_steps = static_cast<double>(last.env_steps);
    t.total.cpu_seconds = last.cpu_seconds;
    t.total.wall_seconds = last.wall_seconds;
  }
  const double episodes = t.total.episodes > 0 ? t.total.episodes
                          : curve.empty()      ? 0
                                               : static_cast<double>(curve.episode(curve.size() - 1));
  for (std::size_t r = 0; r < curve.size(); ++r) {
    CurvePoint p;
    p.episode = static_cast<double>(curve.episode(r));
    p.value = curve.value(r, static_cast<std::size_t>(cr));
    const auto q =
        std::find_if(timing.begin(), timing.end(), [&](const TimingRow& q) { return q.episode == curve.episode(r); });
    if (t.measured && q != timing.end()) {
      p.env_steps = static_cast<double>(q->env_steps), p.cpu_seconds = q->cpu_seconds, p.wall_seconds = q->wall_seconds;
    } else {  // pro rata: every episode costs the same (an estimate, said so in the report)
      const double f = episodes > 0 ? p.episode / episodes : std::nan("");
      p.env_steps = t.total.env_steps >= 0 ? f * t.total.env_steps : std::nan("");
      p.cpu_seconds = f * t.total.cpu_seconds;
      p.wall_seconds = f * t.total.wall_seconds;
      t.measured = false;  // a row without its timing: the timings do not match the curve
    }
    t.curve.push_back(p);
  }
  return t;
}

TrainRecord read_training(const std::filesystem::path& dir, const std::string& figure) {
  return read_training(runs::read_training_log(dir), read_cost(dir / "train_cost.json"), figure);
}

nlohmann::json bench_json(const std::vector<BenchEntry>& entries, const BenchFigures& figures) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& e : entries) {
    nlohmann::json j;
    j["kind"] = e.kind;
    j["row"] = e.row;
    j[figures.objective] = num(e.reward.mean);
    j[figures.objective + "_ci95"] = num(e.reward.ci95);
    j["ci_over"] = e.kind == "learning" ? "seeds" : "test scenarios";
    j["normalised_score"] = num(e.score);
    if (e.summary) {
      nlohmann::json f = nlohmann::json::object();
      for (std::size_t i = 0; i < e.summary->figure_names.size(); ++i)
        f[e.summary->figure_names[i]] = num(e.summary->aggregates[i].mean);
      j["figures"] = f;
    }
    j["cost"] = cost_json(e.cost);
    j["cost_total"] = cost_json(e.total);
    if (e.kind == "learning") {
      j["seeds"] = e.seed_rewards.size();
      nlohmann::json runs = nlohmann::json::array();
      for (std::size_t k = 0; k < e.runs.size(); ++k) {
        nlohmann::json r = cost_json(e.runs[k].total);
        r["seed"] = k + 1;
        r[figures.objective] = k < e.seed_rewards.size() ? num(e.seed_rewards[k]) : nlohmann::json(nullptr);
        r["timing"] = e.runs[k].measured ? "timing.csv" : "estimated";
        runs.push_back(r);
      }
      j["runs"] = runs;
    }
    if (!e.note.empty()) j["note"] = e.note;
    out[e.name] = j;
  }
  return out;
}

std::string bench_markdown(const std::vector<BenchEntry>& entries, const std::string& problem_name,
                           std::size_t test_scenarios, const BenchFigures& figures) {
  std::vector<const ReportFigure*> columns;  // (those some entry reports)
  bool estimated = false;
  for (const auto& c : figures.columns)
    for (const auto& e : entries)
      if (std::isfinite(figure_or_nan(e.summary, c.figure))) {
        columns.push_back(&c);
        break;
      }
  for (const auto& e : entries)
    for (const auto& r : e.runs) estimated = estimated || !r.measured;
  std::string md = fmt::format("# {} — solver benchmark on the {} test scenarios\n\n", problem_name, test_scenarios);
  md += fmt::format(
      "Objective: the test mean of `{}`; for a learning solver the mean over seeds of each seed's test mean, ± 95 % "
      "CI over the seeds; for `nlopt-tune` (the best tuned hand-coded controller) and `dynamic-programming` (the "
      "oracle) ± 95 % CI over the test scenarios. Normalised score: (R − R_worst)/(R_optimal − R_worst) of the mean "
      "reward, where the oracle defines it. Costs: per seed for a learning solver (learning-curve evaluations "
      "included), the best controller's own tuning for `nlopt-tune`, the solve and rollout for the oracle.\n\n",
      figures.objective);
  md += fmt::format("| solver | row | seeds | test {} | normalised score |", figures.objective);
  std::string rule = "|---|---|---|---|---|";
  for (const auto* c : columns) md += fmt::format(" {} |", c->label), rule += "---|";
  md += " wall (s) | CPU (s) | env steps |\n";
  rule += "---|---|---|\n";
  md += rule;
  for (const auto& e : entries) {
    md += fmt::format("| {} | {} | {} | {} ± {} | {} |", e.name, e.row,
                      e.kind == "learning" ? fmt::format("{}", e.seed_rewards.size()) : std::string("—"),
                      cell(e.reward.mean, "{:.4f}"), cell(e.reward.ci95, "{:.2g}"), cell(e.score, "{:.3f}"));
    for (const auto* c : columns)
      md += fmt::format(" {} |", cell(c->scale * figure_or_nan(e.summary, c->figure), "{:.3g}"));
    md += fmt::format(" {} | {} | {} |\n", cell(e.cost.wall_seconds, "{:.1f}"), cell(e.cost.cpu_seconds, "{:.1f}"),
                      cell_count(e.cost.env_steps));
  }
  for (const auto& e : entries) {
    if (e.kind == "tuning" && std::isfinite(e.total.cpu_seconds))
      md += fmt::format("\n`nlopt-tune`: tuning every controller took {:.1f} s CPU, {} environment steps in all.",
                        e.total.cpu_seconds, cell_count(e.total.env_steps));
    if (!e.note.empty()) md += fmt::format("\n`{}`: {}", e.name, e.note);
  }
  if (estimated)
    md +=
        "\n\nSome trainings have no `timing.csv`: their per-point costs in the plot are the run's totals in proportion "
        "to the episodes done (an estimate).";
  md += fmt::format(
      "\n\nPlot: `plots/solver_benchmark.png` (test {} against training CPU time and against environment steps).\n",
      figures.objective);
  return md;
}

void bench_plot(const std::filesystem::path& plots, const std::vector<BenchEntry>& entries,
                const BenchFigures& figures) {
  // Data: one block per learning solver (columns: episode cpu_s env_steps mean lo hi wall_s, mean
  // over seeds at each curve row), then one block of single points for nlopt-tune's cost.
  std::string dat;
  std::vector<std::string> learners;
  // x ranges (log scale) wide enough that the horizontal lines span the whole panel.
  const double inf = std::numeric_limits<double>::infinity();
  double cpu_lo = inf, cpu_hi = 0, steps_lo = inf, steps_hi = 0;
  auto extend = [](double v, double& lo, double& hi) {
    if (std::isfinite(v) && v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  const BenchEntry *tuned = nullptr, *oracle = nullptr;
  for (const auto& e : entries) {
    if (e.kind == "tuning") tuned = &e;
    if (e.kind == "oracle") oracle = &e;
    if (e.kind != "learning" || e.runs.empty()) continue;
    std::size_t n = e.runs.front().curve.size();
    for (const auto& r : e.runs) n = std::min(n, r.curve.size());
    if (n == 0) continue;
    dat += fmt::format("# {}: episode cpu_seconds env_steps {} lo hi wall_seconds (mean over {} seeds)\n", e.name,
                       figures.objective, e.runs.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> y;
      double cpu = 0, steps = 0, wall = 0;
      for (const auto& r : e.runs) {
        y.push_back(r.curve[i].value);
        cpu += r.curve[i].cpu_seconds, steps += r.curve[i].env_steps, wall += r.curve[i].wall_seconds;
      }
      const double k = static_cast<double>(e.runs.size());
      const auto a = aggregate(y);
      extend(cpu / k, cpu_lo, cpu_hi);
      extend(steps / k, steps_lo, steps_hi);
      dat += fmt::format("{} {} {} {} {} {} {}\n", e.runs.front().curve[i].episode, cpu / k, steps / k, a.mean,
                         a.mean - a.ci95, a.mean + a.ci95, wall / k);
    }
    dat += "\n\n";
    learners.push_back(e.name);
  }
  const bool tuned_point =
      tuned && std::isfinite(tuned->cost.cpu_seconds) && tuned->cost.cpu_seconds > 0 && tuned->cost.env_steps > 0;
  if (tuned_point) {
    extend(tuned->cost.cpu_seconds, cpu_lo, cpu_hi);
    extend(tuned->cost.env_steps, steps_lo, steps_hi);
  }
  if (tuned_point)
    dat += fmt::format("# nlopt-tune ({}): cpu_seconds env_steps {}\n{} {} {}\n\n\n", tuned->row, figures.objective,
                       tuned->cost.cpu_seconds, tuned->cost.env_steps, tuned->reward.mean);
  if (learners.empty() && !tuned_point) dat += "# nothing to plot\n0 0 0\n";
  write_atomic(plots / "solver_benchmark.dat", dat);

  const char* colours[] = {"#08519c", "#e6550d", "#31a354", "#756bb1", "#636363", "#d6616b", "#3182bd", "#8c6d31"};
  auto panel = [&](const std::string& xlabel, int xcol, int tuned_col, double lo, double hi, bool key) {
    std::string b = fmt::format("set xlabel {}\nset ylabel {}\n", gp_quote(xlabel), gp_quote("test " + figures.label));
    b += key ? "set key outside right top\n" : "unset key\n";  // one key for both panels
    if (lo <= hi) b += fmt::format("set xrange [{}:{}]\n", lo / 1.5, hi * 1.5);
    std::string p = "plot ";
    bool first = true;
    auto add = [&](const std::string& s) {
      p += (first ? "" : ", ") + s;
      first = false;
    };
    for (std::size_t i = 0; i < learners.size(); ++i)
      add(
          fmt::format("'solver_benchmark.dat' index {} using {}:4:5:6 with yerrorlines lw 2 pt 7 ps 0.6 lc rgb '{}' "
                      "title {} noenhanced",
                      i, xcol, colours[i % 8], gp_quote(learners[i])));
    if (tuned_point)
      add(fmt::format(
          "'solver_benchmark.dat' index {} using {}:3 with points pt 5 ps 1.5 lc rgb '#cb181d' title {} noenhanced",
          learners.size(), tuned_col, gp_quote("nlopt-tune: " + tuned->row + " (its tuning)")));
    if (tuned && std::isfinite(tuned->reward.mean))
      add(fmt::format("{} with lines dt 2 lw 2 lc rgb '#cb181d' title {} noenhanced", tuned->reward.mean,
                      gp_quote("best tuned: " + tuned->row)));
    if (oracle && std::isfinite(oracle->reward.mean))
      add(fmt::format("{} with lines dt 3 lw 2 lc rgb 'black' title 'optimal (DP oracle)'", oracle->reward.mean));
    if (first) add("0 with lines notitle");
    return b + p + "\n";
  };
  std::string body =
      fmt::format("set multiplot layout 2,1 title {}\n",
                  gp_quote(fmt::format("Solver benchmark: test {} against training cost (mean over seeds, 95 % CI)",
                                       figures.label)));
  body += learners.empty() && !tuned_point ? "set xrange [0:1]\n" : "set logscale x\nset format x '10^{%L}'\n";
  body += "set lmargin at screen 0.08\nset rmargin at screen 0.62\n";  // both panels the same width
  body += panel("training CPU time (s)", 2, 1, cpu_lo, cpu_hi, true);
  body += panel("environment steps", 3, 2, steps_lo, steps_hi, false);
  body += "unset multiplot\n";
  render_plot(plots, "solver_benchmark", body, 1250, 900);
}

}  // namespace mdp::app
