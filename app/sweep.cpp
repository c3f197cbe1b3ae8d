#include "sweep.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/parallel.hpp"
#include "mdp/progress.hpp"
#include "mdp/runs/train.hpp"
#include "mpi_runner.hpp"

namespace mdp::app {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double parse_number(const std::string& spec, const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument("x");
    return v;
  } catch (const std::exception&) {
    throw Error(fmt::format("--grid {}: '{}' is not a finite number", spec, s));
  }
}

std::string safe_label(const std::string& s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '=' || c == ',')
               ? c
               : '_';
  return out;
}

}  // namespace

GridAxis parse_grid(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw Error(fmt::format("--grid {}: expected key=v1,v2,... or key=start:stop:step", spec));
  GridAxis axis{spec.substr(0, eq), {}};
  const std::string rhs = spec.substr(eq + 1);
  if (rhs.find(':') != std::string::npos) {
    auto parts = split(rhs, ':');
    if (parts.size() != 3) throw Error(fmt::format("--grid {}: a range is start:stop:step", spec));
    const double a = parse_number(spec, parts[0]), b = parse_number(spec, parts[1]), st = parse_number(spec, parts[2]);
    if (st == 0 || (b - a) / st < 0)
      throw Error(fmt::format("--grid {}: step {} does not go from {} to {}", spec, st, a, b));
    const auto n = static_cast<long>(std::floor((b - a) / st + 1e-9));
    if (n > 100000) throw Error(fmt::format("--grid {}: {} points is too many", spec, n + 1));
    for (long i = 0; i <= n; ++i) axis.values.push_back(fmt::format("{:.12g}", a + static_cast<double>(i) * st));
  } else {
    for (const auto& v : split(rhs, ',')) {
      if (v.empty()) throw Error(fmt::format("--grid {}: empty value", spec));
      axis.values.push_back(v);
    }
  }
  return axis;
}

void check_solver_axes(const std::vector<GridAxis>& grid, const Solver& solver, const std::string& solver_type) {
  const auto params = solver.parameters();
  for (const auto& axis : grid) {
    if (!axis.key.starts_with("solver.")) continue;
    const auto i = params.find(std::string_view(axis.key).substr(7));
    if (!i) continue;
    const Parameter& p = params[*i];
    const std::string axis_text = fmt::format("--grid {}={}", axis.key, fmt::join(axis.values, ","));
    const std::string takes =
        fmt::format("{}'s parameter '{}'{} takes {}", solver_type, p.name,
                    p.description.empty() ? "" : fmt::format(" ({})", p.description), p.describe_range());
    for (const auto& text : axis.values) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
        throw Error(fmt::format("{}: '{}' is not a number; {}", axis_text, text, takes));
      if (p.integer && v != std::floor(v))
        throw Error(fmt::format("{}: {} is not a whole number; {}", axis_text, text, takes));
      if (!p.contains(v)) throw Error(fmt::format("{}: {} is out of range; {}", axis_text, text, takes));
    }
  }
}

std::vector<Job> make_jobs(const SweepSpec& spec) {
  std::vector<std::map<std::string, std::string>> points{{}};
  std::vector<std::vector<std::pair<std::string, std::string>>> ordered{{}};
  for (const auto& axis : spec.grid) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& p : ordered)
      for (const auto& v : axis.values) {
        auto q = p;
        q.emplace_back(axis.key, v);
        next.push_back(q);
      }
    ordered = next;
  }
  std::vector<Job> jobs;
  for (const auto& p : ordered) {
    std::string label;
    std::map<std::string, std::string> settings;
    std::vector<std::string> sets = spec.sets;
    for (const auto& [k, v] : p) {
      label += (label.empty() ? "" : ",") + k + "=" + v;
      settings[k] = v;
      put_set(sets, k + "=" + v);
    }
    if (label.empty()) label = "default";
    for (int s = 0; s < spec.seeds; ++s) {
      Job j;
      j.point_label = label;
      j.settings = settings;
      j.sets = sets;
      j.seed_index = s;
      j.seed = spec.seed_base + static_cast<std::uint64_t>(s);
      j.dir = spec.out / "points" / safe_label(label) / fmt::format("seed{}", j.seed);
      jobs.push_back(std::move(j));
    }
  }
  return jobs;
}

nlohmann::json figures_json(const EvalSummary& s) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < s.figure_names.size(); ++i)
    j[s.figure_names[i]] = {{"mean", s.aggregates[i].mean}, {"ci95", s.aggregates[i].ci95}};
  return j;
}

JobResult run_job(Context& ctx, const SweepSpec& spec, const Job& job, int solver_threads,
                  const std::function<void(long, long)>& progress) {
  JobResult r;
  r.point_label = job.point_label;
  r.settings = job.settings;
  r.seed_index = job.seed_index;
  r.seed = job.seed;
  r.dir = job.dir;
  const auto done = job.dir / "done.json";
  if (std::filesystem::exists(done)) {
    auto j = nlohmann::json::parse(read_file(done), nullptr, false);
    if (!j.is_discarded() && j.contains("figures")) {
      r.figures = j["figures"];
      r.diverged = j.value("diverged", false);
      r.train_seconds = j.value("train_seconds", 0.0);
      r.env_steps = j.value("env_steps", 0L);
      return r;
    }
  }
  std::shared_ptr<const Problem> problem;
  {
    std::lock_guard lock(ctx.load_mutex);
    std::vector<Override> ov;
    for (const auto& s : job.sets) ov.push_back(parse_override(s));
    problem = Problem::load(spec.problem_file, ctx.registry, std::move(ov), spec.solver);
  }
  auto solver = problem->make_solver();
  check_overrides(*problem);
  std::filesystem::create_directories(job.dir);
  write_atomic(job.dir / "resolved.yaml", problem->resolved_yaml());
  SolveOptions opt;
  opt.seed = job.seed;
  opt.out_dir = job.dir;
  opt.eval_every = spec.eval_every;
  opt.checkpoint_every = spec.checkpoint_every;
  opt.resume = true;
  opt.threads = solver_threads;
  SolveHooks hooks;
  hooks.stop = StopCondition(&ctx.stop);
  if (progress) hooks.progress = [&progress](long d, long t, const std::string&) { progress(d, t); };
  hooks.on_evaluation = [&job](const TrainingLog& log) { runs::write_training_log(job.dir, log); };
  SolveResult res;
  try {
    res = solver->solve(*problem, opt, hooks);
    runs::write_training_log(job.dir, res.log);
  } catch (const NumericError& e) {
    // A diverging setting is a result of the sweep (e.g. too large a learning rate), not a crash.
    r.diverged = true;
    nlohmann::json j{{"point", job.point_label}, {"settings", job.settings}, {"seed", job.seed},
                     {"diverged", true},         {"error", e.what()},        {"figures", nlohmann::json::object()}};
    write_atomic(done, j.dump(2) + "\n");
    r.figures = nlohmann::json::object();
    return r;
  }
  if (is_interrupted(res.status))
    throw Error(fmt::format("{}: interrupted; rerun the same command to resume", job.dir.string()));
  const auto eval = evaluate(*problem, *res.policy, job.point_label, problem->test_scenarios(), solver_threads);
  r.figures = figures_json(eval);
  r.train_seconds = res.seconds;
  r.env_steps = res.env_steps;
  nlohmann::json j{{"point", job.point_label},
                   {"settings", job.settings},
                   {"seed", job.seed},
                   {"figures", r.figures},
                   {"train_seconds", res.seconds},
                   {"env_steps", res.env_steps},
                   {"policy", res.policy_file.string()}};
  write_atomic(done, j.dump(2) + "\n");
  return r;
}

std::vector<PointSummary> summarise(const std::vector<JobResult>& results) {
  std::vector<PointSummary> out;
  for (const auto& r : results) {
    auto it = std::find_if(out.begin(), out.end(), [&](const PointSummary& p) { return p.label == r.point_label; });
    if (it == out.end()) {
      out.push_back({r.point_label, r.settings, {}, 0});
      it = out.end() - 1;
    }
    ++it->seeds;
  }
  for (auto& p : out) {
    std::vector<const JobResult*> rs;
    for (const auto& r : results)
      if (r.point_label == p.label && !r.diverged) rs.push_back(&r);
    p.diverged = p.seeds - static_cast<int>(rs.size());
    if (rs.empty()) continue;
    for (const auto& [name, v] : rs.front()->figures.items()) {
      std::vector<double> xs;
      for (const auto* r : rs) xs.push_back(r->figures[name]["mean"].get<double>());
      Aggregate a = aggregate(xs);
      if (rs.size() == 1) a.ci95 = v["ci95"].get<double>();
      p.figures[name] = a;
    }
  }
  return out;
}

void write_sweep_outputs(const SweepSpec& spec, const std::vector<JobResult>& results) {
  const auto points = summarise(results);
  nlohmann::json j;
  j["problem"] = spec.problem_file;
  j["seeds"] = spec.seeds;
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : spec.grid) axes.push_back({{"key", a.key}, {"values", a.values}});
  j["grid"] = axes;
  j["points"] = nlohmann::json::array();
  for (const auto& p : points) {
    nlohmann::json pj{{"label", p.label}, {"settings", p.settings}, {"seeds", p.seeds}, {"diverged", p.diverged}};
    for (const auto& [n, a] : p.figures) pj["figures"][n] = {{"mean", a.mean}, {"ci95", a.ci95}};
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& r : results)
      if (r.point_label == p.label)
        runs.push_back({{"seed", r.seed}, {"figures", r.figures}, {"diverged", r.diverged}});
    pj["runs"] = runs;
    j["points"].push_back(pj);
  }
  write_atomic(spec.out / "sweep.json", j.dump(2) + "\n");
  // Timings vary from run to run (and with the number of MPI ranks): kept out of sweep.json so
  // that the outputs above are the same bytes whoever ran the jobs.
  nlohmann::json timing = nlohmann::json::array();
  for (const auto& r : results)
    timing.push_back({{"point", r.point_label}, {"seed", r.seed}, {"train_seconds", r.train_seconds}});
  write_atomic(spec.out / "timing.json", nlohmann::json{{"runs", timing}}.dump(2) + "\n");
  // CSV and Markdown: one row per point, every figure's mean and ci95.
  if (points.empty()) return;
  std::vector<std::string> names;
  for (const auto& p : points)
    if (names.empty())
      for (const auto& [n, a] : p.figures) names.push_back(n);
  std::string csv = "point";
  for (const auto& a : spec.grid) csv += "," + a.key;
  csv += ",seeds,diverged";
  for (const auto& n : names) csv += "," + n + "," + n + "_ci95";
  csv += "\n";
  std::string md = "| point | seeds |";
  for (const auto& n : names) md += " " + n + " |";
  md += "\n|---|---|";
  for (std::size_t i = 0; i < names.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& p : points) {
    csv += "\"" + p.label + "\"";
    for (const auto& a : spec.grid) csv += "," + p.settings.at(a.key);
    csv += fmt::format(",{},{}", p.seeds, p.diverged);
    md += fmt::format("| {} | {}{} |", p.label, p.seeds, p.diverged ? fmt::format(" ({} diverged)", p.diverged) : "");
    for (const auto& n : names) {
      if (!p.figures.count(n)) {
        csv += ",,";
        md += " diverged |";
        continue;
      }
      const auto& a = p.figures.at(n);
      csv += fmt::format(",{},{}", a.mean, a.ci95);
      md += fmt::format(" {:.4g} ± {:.2g} |", a.mean, a.ci95);
    }
    csv += "\n";
    md += "\n";
  }
  write_atomic(spec.out / "sweep.csv", csv);
  write_atomic(spec.out / "table.md", md);
}

std::vector<JobResult> run_sweep(Context& ctx, const SweepSpec& spec) {
  auto jobs = make_jobs(spec);
  if (mpi::distributed()) {  // under mpirun -np N > 1: jobs over the ranks, outputs from rank 0
    auto results = mpi::run_jobs(ctx, spec, jobs);
    if (mpi::rank() == 0) write_sweep_outputs(spec, results);
    return results;
  }
  std::vector<JobResult> results(jobs.size());
  std::vector<std::atomic<long>> done(jobs.size()), total(jobs.size());
  Progress bar("sweep", 1000, spec.progress);
  std::mutex mu;
  auto report = [&] {
    // Jobs not started yet count as large as the average started one, so the bar never runs backwards
    // when a new job reveals its size.
    long d = 0, t = 0, known = 0, known_total = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (const long ti = total[i].load(); ti > 0) {
        ++known;
        known_total += ti;
      }
    const long unknown_size = known > 0 ? std::max(1L, known_total / known) : 1;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      d += done[i].load();
      const long ti = total[i].load();
      t += ti > 0 ? ti : unknown_size;
    }
    bar.update(t > 0 ? d * 1000 / t : 0, fmt::format("{} jobs", jobs.size()));
  };
  parallel_for(jobs.size(), spec.threads, [&](std::size_t i, int) {
    results[i] = run_job(ctx, spec, jobs[i], 1, [&, i](long d, long t) {
      done[i] = d;
      total[i] = t;
      report();
    });
    done[i] = total[i] = std::max(1L, total[i].load());
    report();
  });
  bar.finish();
  write_sweep_outputs(spec, results);
  return results;
}

}  // namespace mdp::app
