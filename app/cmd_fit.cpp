// mdp fit: calibrate a problem's model to logged runs (docs/calibration.md). Writes the fitted
// problem (complete, self-contained: file names made absolute), fit.json beside it (estimates,
// 95 % intervals, correlations, warnings, errors per log and output, the cost history) and plots
// of measured against simulated outputs and of the residuals; --validate and --cross-validate
// report the same errors on runs the fit did not see.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/fit.hpp"
#include "mdp/progress.hpp"
#include "mdp/run_log.hpp"
#include "plot.hpp"
#include "report_html.hpp"
#include "run_record.hpp"

namespace mdp::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct FitOpts {
  ProblemOptions problem;
  std::vector<std::string> logs, validate;
  std::string out;
  bool cross_validate = false, no_plots = false, quiet = false;
  optim::FitOptions fit;
};

/// A number for JSON: NaN and infinities become null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json errors_json(const std::vector<optim::OutputError>& errors) {
  json out = json::array();
  for (const auto& e : errors)
    out.push_back({{"log", e.log},
                   {"output", e.output},
                   {"count", e.count},
                   {"rmse", num(e.rmse)},
                   {"max_error", num(e.max_abs)}});
  return out;
}

json parameter_json(const optim::FitParameter& p) {
  json j{{"key", p.key},
         {"estimate", p.estimate},
         {"ci95", p.determined ? json::array({p.ci_lo, p.ci_hi}) : json(nullptr)},
         {"determined", p.determined},
         {"scale", p.log_scale ? "log" : "linear"},
         {"sd", num(p.sd)},
         {"bounds", {p.min, p.max}},
         {"at_bound", p.at_bound}};
  if (std::isfinite(p.boot_lo)) j["ci95_bootstrap"] = {p.boot_lo, p.boot_hi};
  if (!p.log.empty()) j["log"] = p.log;
  return j;
}

/// How the ci95_bootstrap intervals were made (null: --bootstrap not asked for).
json bootstrap_json(const optim::FitBootstrap& b) {
  if (b.method.empty() && b.reason.empty()) return nullptr;
  if (b.method.empty()) return {{"method", nullptr}, {"reason", b.reason}};
  json j{{"method", b.method},
         {"replicates", b.replicates},
         {"failed", b.failed},
         {"seconds", b.seconds},
         {"interval", "2.5 and 97.5 percentiles of the refits' estimates"}};
  if (b.method == "logs")
    j["logs"] = b.blocks;
  else
    j["block_length"] = b.block_length, j["fewest_blocks"] = b.blocks;
  return j;
}

json result_json(const optim::FitResult& r) {
  json params = json::array(), starts = json::array(), keys = json::array(), matrix = json::array();
  for (const auto& p : r.parameters) {
    (p.log.empty() ? params : starts).push_back(parameter_json(p));
    keys.push_back(p.log.empty() ? p.key : fmt::format("{} ({})", p.key, p.log));
  }
  for (const auto& row : r.correlation) {
    json jr = json::array();
    for (double v : row) jr.push_back(num(v));
    matrix.push_back(jr);
  }
  // The covariance of the model parameters in their scales (log: of the logarithm), for plants
  // drawn from this fit (plant_variation: {from_fit: fit.json}).
  json cov = json::array();
  for (std::size_t a = 0; a < r.parameters.size(); ++a) {
    if (!r.parameters[a].log.empty()) continue;
    json jr = json::array();
    for (std::size_t b = 0; b < r.parameters.size(); ++b)
      if (r.parameters[b].log.empty()) jr.push_back(num(r.correlation[a][b] * r.parameters[a].sd * r.parameters[b].sd));
    cov.push_back(jr);
  }
  json history = json::array();
  for (double c : r.cost_history) history.push_back(num(c));
  return {{"parameters", params},
          {"start_states", starts},
          {"correlation", {{"keys", keys}, {"matrix", matrix}}},
          {"covariance", cov},
          {"warnings", r.warnings},
          {"errors", errors_json(r.errors)},
          {"cost", r.cost},
          {"residuals", r.residuals},
          {"residual_variance", num(r.residual_variance)},
          {"evaluations", r.evals},
          {"failed_evaluations", r.failed_evals},
          {"cost_history", history},
          {"seconds", r.seconds},
          {"status", std::string(to_string(r.status))},
          {"bootstrap", bootstrap_json(r.bootstrap)}};
}

/// Sets the node at `segments` of `tree` (which exists) to `value`.
void set_at(YAML::Node tree, const std::vector<std::string>& segments, const std::string& value) {
  YAML::Node cur = tree;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    YAML::Node next = cur.IsSequence() ? cur[std::stoul(segments[i])] : cur[segments[i]];
    if (i + 1 == segments.size()) {
      next = value;
      return;
    }
    cur.reset(next);
  }
}

/// The fitted problem as one file that loads from any folder: its resolved configuration (every
/// value used, the estimates in) with every file name it reads made absolute, its plants drawn
/// from the fit (`plant_variation: {from_fit: FIT_JSON}`, for `mdp compare --mismatch`).
std::string fitted_yaml(const Problem& fitted, const std::vector<std::string>& logs, const fs::path& fit_json,
                        bool plants_from_fit) {
  const auto& doc = fitted.config();
  YAML::Node tree = YAML::Clone(doc.resolved);
  const fs::path base = fs::absolute(doc.base_dir);
  for (const auto& segs : doc.file_keys) {
    YAML::Node cur = tree;
    bool found = true;
    for (const auto& s : segs) {
      YAML::Node next = cur.IsSequence() ? cur[std::stoul(s)] : cur[s];
      if (!next.IsDefined()) {
        found = false;
        break;
      }
      cur.reset(next);
    }
    if (!found || !cur.IsScalar()) continue;
    const fs::path p(cur.as<std::string>());
    if (p.is_relative()) set_at(tree, segs, (base / p).lexically_normal().string());
  }
  if (tree["plugins"] && tree["plugins"].IsSequence())
    for (std::size_t i = 0; i < tree["plugins"].size(); ++i) {
      const fs::path p(tree["plugins"][i].as<std::string>());
      if (p.is_relative()) tree["plugins"][i] = (base / p).lexically_normal().string();
    }
  if (plants_from_fit) {
    tree.remove("plant_variation");
    tree["plant_variation"]["from_fit"] = fit_json.string();
  }
  YAML::Emitter out;
  out << tree;
  std::string head = fmt::format(
      "# Fitted by `mdp fit {}` to {} (estimates and intervals: fit.json beside; plants under `mdp compare "
      "--mismatch L` drawn from its covariance at L standard deviations).\n",
      fs::absolute(fitted.source_file()).string(), fmt::join(logs, ", "));
  return head + out.c_str() + "\n";
}

std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : fs::path(s).stem().string()) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return out;
}

/// Measured against simulated, and the residuals over time, for each output of one log.
void plot_log(const Problem& fitted, const RunLog& log, const std::vector<optim::FitParameter>& start,
              const fs::path& dir, const std::string& prefix) {
  const auto trace = optim::trace_log(fitted, log, start);
  const auto& outs = fitted.fit()->outputs;
  for (std::size_t k = 0; k < outs.size(); ++k) {
    const std::string name = fmt::format("{}{}_{}", prefix, safe_name(log.file), safe_name(outs[k].name));
    std::ostringstream data;
    data << "# time_s measured simulated residual\n";
    for (std::size_t r = 0; r < trace.time.size(); ++r) {
      const double m = trace.measured[r * outs.size() + k], s = trace.simulated[r * outs.size() + k];
      data << fmt::format("{} {} {} {}\n", trace.time[r], std::isnan(m) ? "NaN" : fmt::format("{}", m), s,
                          std::isnan(m) ? "NaN" : fmt::format("{}", s - m));
    }
    write_atomic(dir / (name + ".dat"), data.str());
    std::string body = fmt::format(
        "set title {} noenhanced\nset xlabel 'time (min)'\nset ylabel {} noenhanced\nset key top right\nset grid\n"
        "set datafile missing 'NaN'\n"
        "plot '{}.dat' using ($1/60):2 with points pt 7 ps 0.3 lc rgb '#808080' title 'measured', "
        "'' using ($1/60):3 with lines lw 2 lc rgb '#c03020' title 'fitted model'\n",
        gp_quote(fmt::format("{}: measured and fitted {}", log.file, outs[k].name)), gp_quote(outs[k].name), name);
    render_plot(dir, name, body, 1000, 500);
    body = fmt::format(
        "set title {} noenhanced\nset xlabel 'time (min)'\nset ylabel {} noenhanced\nset grid\nunset key\n"
        "set datafile missing 'NaN'\nplot '{}.dat' using ($1/60):4 with points pt 7 ps 0.3 lc rgb '#2050a0', 0 with "
        "lines lc rgb 'black'\n",
        gp_quote(fmt::format("{}: residuals of {} (simulated - measured)", log.file, outs[k].name)),
        gp_quote("residual of " + outs[k].name), name);
    render_plot(dir, name + "_residuals", body, 1000, 400);
  }
}

std::vector<RunLog> read_logs(const Problem& p, const std::vector<std::string>& files) {
  std::vector<RunLog> logs;
  for (const auto& f : files) logs.push_back(read_run_log(f, p));
  return logs;
}

void print_errors(const std::string& what, const std::vector<optim::OutputError>& errors) {
  for (const auto& e : errors)
    fmt::print("  {} {} {}: RMSE {:.4g}, max error {:.4g} ({} values)\n", what, e.log, e.output, e.rmse, e.max_abs,
               e.count);
}

void print_result(const optim::FitResult& r) {
  for (const auto& p : r.parameters) {
    const std::string who = p.log.empty() ? p.key : fmt::format("{} ({})", p.key, p.log);
    if (p.determined && std::isfinite(p.boot_lo))
      fmt::print("  {} = {:.6g}  95 % [{:.6g}, {:.6g}], bootstrap [{:.6g}, {:.6g}]\n", who, p.estimate, p.ci_lo,
                 p.ci_hi, p.boot_lo, p.boot_hi);
    else if (p.determined)
      fmt::print("  {} = {:.6g}  95 % [{:.6g}, {:.6g}]\n", who, p.estimate, p.ci_lo, p.ci_hi);
    else
      fmt::print("  {} = {:.6g}  not determined by these runs\n", who, p.estimate);
  }
  for (const auto& w : r.warnings) fmt::print("  warning: {}\n", w);
  const auto& b = r.bootstrap;
  if (!b.method.empty())
    fmt::print("  bootstrap over {}: {} refits ({} failed), {:.2f} s\n", b.method, b.replicates, b.failed, b.seconds);
  else if (!b.reason.empty())
    fmt::print("  no bootstrap: {}\n", b.reason);
  print_errors("fit", r.errors);
  fmt::print("  cost {:.6g} over {} values (residual variance {:.4g}), {} evaluations ({} failed), {:.2f} s\n", r.cost,
             r.residuals, r.residual_variance, r.evals, r.failed_evals, r.seconds);
}

void run_fit(Context& ctx, const FitOpts& o) {
  auto problem = load_problem(ctx, o.problem);
  check_overrides(*problem);
  if (!problem->fit())
    throw Error(fmt::format("{}: no fit: section (what to estimate; docs/calibration.md)", o.problem.file));
  if (o.out.empty()) throw Error("mdp fit: --out FITTED.yaml is required");
  const auto logs = read_logs(*problem, o.logs);
  const auto held_out = read_logs(*problem, o.validate);

  auto opts = o.fit;
  opts.stop = StopCondition(&ctx.stop);
  Progress bar("fit", opts.max_evals, !o.quiet);
  opts.progress = [&](long done, long, double best) { bar.update(done, fmt::format("cost {:.6g}", best)); };
  const auto result = optim::fit_logs(*problem, logs, opts);
  bar.finish();
  fmt::print("fitted {} to {}:\n", o.problem.file, fmt::join(o.logs, ", "));
  print_result(result);

  const auto estimates = result.overrides();
  const auto fitted = problem->with_overrides(estimates);
  json doc = result_json(result);
  doc["problem"] = fs::absolute(o.problem.file).string();
  doc["fitted"] = fs::absolute(o.out).string();
  doc["logs"] = o.logs;

  const fs::path dir = fs::absolute(o.out).parent_path();
  fs::create_directories(dir);
  const fs::path plots = dir / "plots";
  if (!o.no_plots) {
    fs::create_directories(plots);
    for (const auto& l : logs) plot_log(*fitted, l, result.parameters, plots, "fit_");
  }

  if (!held_out.empty()) {  // the fitted model on runs it did not see (their start states estimated)
    auto v = o.fit;
    v.model = false;
    v.fixed = estimates;
    const auto vr = optim::fit_logs(*problem, held_out, v);
    print_errors("validate", vr.errors);
    doc["validation"] = {{"logs", o.validate}, {"errors", errors_json(vr.errors)}};
    json st = json::array();
    for (const auto& p : vr.parameters) st.push_back(parameter_json(p));
    doc["validation"]["start_states"] = st;
    if (!o.no_plots)
      for (const auto& l : held_out) plot_log(*fitted, l, vr.parameters, plots, "validate_");
  }

  if (o.cross_validate) {  // leave one log out at a time: fit on the others, errors on it
    if (logs.size() < 2) throw Error("mdp fit --cross-validate: give at least two logs");
    json folds = json::array();
    for (std::size_t i = 0; i < logs.size(); ++i) {
      std::vector<RunLog> rest;
      for (std::size_t k = 0; k < logs.size(); ++k)
        if (k != i) rest.push_back(logs[k]);
      auto f = o.fit;
      f.stop = opts.stop;
      f.bootstrap = 0;
      const auto fold = optim::fit_logs(*problem, rest, f);
      auto v = o.fit;
      v.model = false;
      v.fixed = fold.overrides();
      const auto vr = optim::fit_logs(*problem, {logs[i]}, v);
      print_errors(fmt::format("left out (fit on {} others):", rest.size()), vr.errors);
      json params = json::array();
      for (const auto& p : fold.parameters)
        if (p.log.empty()) params.push_back(parameter_json(p));
      folds.push_back({{"left_out", logs[i].file}, {"parameters", params}, {"errors", errors_json(vr.errors)}});
    }
    doc["cross_validation"] = folds;
  }

  write_atomic(dir / "fit.json", doc.dump(2) + "\n");
  bool plants_from_fit = true;  // (fit.json must give a distribution: transition keys, all determined)
  try {
    fitted_plant_variation(dir / "fit.json", "");
  } catch (const Error& e) {
    plants_from_fit = false;
    fmt::print("note: {}'s plant_variation stays the problem's: no plants can be drawn from this fit ({})\n", o.out,
               e.what());
  }
  write_atomic(o.out, fitted_yaml(*fitted, o.logs, dir / "fit.json", plants_from_fit));
  write_run_record(dir / "run.json", ctx.start, {{"fit", result.seconds}});
  fmt::print("wrote {}, {}{} and {}\n", o.out, (dir / "fit.json").string(), o.no_plots ? "" : ", plots/",
             write_report(dir).string());
}

}  // namespace

void add_fit_command(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<FitOpts>();
  auto* cmd = app.add_subcommand("fit", "calibrate the model's fit: parameters to logged runs (docs/calibration.md)");
  add_problem_options(*cmd, o->problem);
  cmd->add_option("--logs", o->logs, "logged runs to fit (CSV, comma-separated)")->required()->delimiter(',');
  cmd->add_option("--out", o->out, "the fitted problem file to write (fit.json and plots/ beside it)")->required();
  cmd->add_option("--validate", o->validate, "held-out runs: the fitted model's errors on them")->delimiter(',');
  cmd->add_flag("--cross-validate", o->cross_validate, "leave one log out at a time: fit on the rest, errors on it");
  cmd->add_option("--starts", o->fit.starts, "local searches of the global stage")
      ->default_val(o->fit.starts)
      ->transform(whole_number(1, 1000));
  cmd->add_option("--max-evals", o->fit.max_evals, "simulations of every log, in all")
      ->default_val(o->fit.max_evals)
      ->transform(whole_number(10));
  cmd->add_option("--local", o->fit.local, "NLopt local algorithm (LN_*)")->default_val(o->fit.local);
  cmd->add_option("--seed", o->fit.seed, "seed of the global stage's start points")->default_val(o->fit.seed);
  cmd->add_option("--threads", o->fit.threads, "logs simulated side by side (0: all cores)")
      ->default_val(o->fit.threads)
      ->transform(thread_count());
  cmd->add_option("--bootstrap", o->fit.bootstrap,
                  "bootstrap replicates for ci95_bootstrap (refits on resampled logs or residual blocks; 0: none)")
      ->default_val(o->fit.bootstrap)
      ->transform(whole_number(0, 100000));
  cmd->add_flag("--no-plots", o->no_plots, "write no plots");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([&ctx, o] { run_fit(ctx, *o); });
}

}  // namespace mdp::app
