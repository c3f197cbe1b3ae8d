// Exogenous signals: the strict CSV reader (FILE:LINE errors on untrusted input), interpolation
// and periodic wrap, per-scenario draws and the sampling an episode holds over each step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mdp/problem.hpp"
#include "mdp/signals.hpp"
#include "test_plugins.hpp"
#include "test_util.hpp"

namespace mdp::test {
namespace {

std::filesystem::path write(const TempDir& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const TimeSeries::Column kCol{"t", "v", 0.0, 10.0, 1.0};

std::string read_error(const std::filesystem::path& p, bool periodic = false) {
  return error_of([&] { TimeSeries::read_csv(p, kCol, periodic); });
}

TEST(Signals, CsvBadInputsNameFileAndLine) {
  TempDir d("signals");
  struct Case {
    const char* text;
    const char* line;
    const char* message;
  };
  const Case cases[] = {
      {"t,v\n0,1\n2,2\n1,3\n", ":4:", "before the previous row"},
      {"t,v\n0,1\n1,2\n1,3\n", ":4:", "appears twice"},
      {"t,v\n0,1\n1,nan\n", ":3:", "not a finite number"},
      {"t,v\n0,1\n1,abc\n", ":3:", "not a finite number"},
      {"t,v\n0,1\n1,\n", ":3:", "not a finite number"},
      {"t,v\n0,1\n1,2 3\n", ":3:", "not a finite number"},
      {"t,v\n0,1\n1,inf\n", ":3:", "not a finite number"},
      {"t,w\n0,1\n1,2\n", ":1:", "no column 'v'"},
      {"t,v\n0,1\n1,11\n", ":3:", "outside the declared bounds"},
      {"t,v\n0,1\n1,-0.5\n", ":3:", "outside the declared bounds"},
      {"t,v\n0,1\n1\n", ":3:", "1 cells, the header has 2"},
      {"t,v\n0,1\n\n1,2\n", ":3:", "blank line"},
      {"t,v\n0,1\n", ":2:", "at least two rows"},
      {"", ":1:", "empty"},
  };
  for (const auto& c : cases) {
    const auto e = read_error(write(d, "bad.csv", c.text));
    EXPECT_NE(e.find("bad.csv" + std::string(c.line)), std::string::npos) << c.text << " -> " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.text << " -> " << e;
  }
  EXPECT_NE(read_error(write(d, "p.csv", "t,v\n1,1\n2,2\n"), true).find("start at 0"), std::string::npos);
}

TEST(Signals, BomCrlfAndMissingFinalNewlineAccepted) {
  TempDir d("signals");
  const auto s = TimeSeries::read_csv(write(d, "ok.csv", "\xEF\xBB\xBFt,v,x\r\n0,1,9\r\n1,3,9\r\n2,5,9"), kCol, false);
  ASSERT_EQ(s.times().size(), 3u);
  EXPECT_EQ(s.values()[2], 5.0);
}

TEST(Signals, LinearInterpolationAndPeriodicWrap) {
  const TimeSeries even({0, 1, 2, 4}, {0, 2, 2, 6}, true);  // uneven spacing: binary search
  EXPECT_DOUBLE_EQ(even.at(0.25), 0.5);
  EXPECT_DOUBLE_EQ(even.at(3.0), 4.0);
  EXPECT_DOUBLE_EQ(even.at(4.0 + 0.25), 0.5);               // period 4
  EXPECT_DOUBLE_EQ(even.at(-1.0), 4.0);                     // t = 3 of the previous period
  const TimeSeries uniform({0, 1, 2}, {0, 10, 20}, false);  // evenly spaced: direct index
  EXPECT_DOUBLE_EQ(uniform.at(1.5), 15.0);
  EXPECT_DOUBLE_EQ(uniform.at(7.0), 20.0);  // held past the end
}

// A drift problem with a speed signal read by a sensor and a metric.
std::string signal_problem(const std::filesystem::path& dir, const std::string& signal_extra = "") {
  return drift_problem("{type: test-drift}", "{type: test-reward}",
                       "dt: 2\n"
                       "signals:\n"
                       "  speed: {files: [a.csv, b.csv], time: t, column: v, min: 0, max: 100, periodic: true, "
                       "offset: period" +
                           signal_extra +
                           "}\n"
                           "sensors:\n"
                           "  speed: {type: signal, signal: speed}\n"
                           "metrics:\n"
                           "  mean_speed: {type: mean, signal: speed}\n"
                           "scenarios: {test: {count: 20, seed: 5}, train: {count: 3, seed: 6}}\n") +
         "# " + dir.string() + "\n";
}

TEST(Signals, ScenariosCarryDrawsAndEpisodesHoldSamples) {
  TempDir d("signals");
  write(d, "a.csv", "t,v\n0,0\n10,20\n20,0\n");
  write(d, "b.csv", "t,v\n0,50\n8,50\n");
  Registry reg;
  register_core_plugins(reg);
  register_test_plugins(reg);
  const auto p = Problem::load_string(signal_problem(d.path()), "sig.yaml", reg, {}, d.path());
  ASSERT_EQ(p->signals().names(), std::vector<std::string>({"speed"}));
  ASSERT_EQ(p->scenario_size(), 4u);
  bool seen[2] = {false, false};
  for (const auto& s : p->test_scenarios()) {
    ASSERT_EQ(s.size(), 4u);
    const auto f = static_cast<std::size_t>(s[2]);
    seen[f] = true;
    EXPECT_GE(s[3], 0.0);
    EXPECT_LT(s[3], f == 0 ? 20.0 : 8.0);  // offset uniform over the drawn file's period
  }
  EXPECT_TRUE(seen[0] && seen[1]);
  auto ep = p->make_episode(1);
  const std::vector<double> scen = {0.0, 0.0, 0.0, 3.0};  // file a, offset 3 s
  p->reset(ep, scen);
  const auto speed = *p->find_sensor("speed");
  for (int k = 0; k < 12; ++k) {
    const double t = 3.0 + 2.0 * k, tw = std::fmod(t, 20.0);
    const double expected = tw <= 10 ? 2.0 * tw : 2.0 * (20.0 - tw);
    EXPECT_NEAR(p->observe(ep).sensors[speed], expected, 1e-12) << k;
    p->step(ep, 1);
    EXPECT_NEAR(ep.step_signals[0], expected, 1e-12) << k;  // held over the step: its start's sample
    EXPECT_NEAR(p->signal(ep, p->metrics()[0]), expected, 1e-12);
  }
  // A bare start state takes the default draws (first file, offset 0).
  p->reset(ep, std::vector<double>{0.0, 0.0});
  EXPECT_EQ(ep.signals[0], 0.0);
  EXPECT_NE(error_of([&] {
              p->reset(ep, std::vector<double>{0.0, 0.0, 2.0, 0.0});
            }).find("speed.file"),
            std::string::npos);
}

TEST(Signals, ProblemErrorsNamePositions) {
  TempDir d("signals");
  write(d, "a.csv", "t,v\n0,0\n10,200\n");
  write(d, "b.csv", "t,v\n0,50\n8,50\n");
  Registry reg;
  register_core_plugins(reg);
  register_test_plugins(reg);
  const auto e = error_of([&] { Problem::load_string(signal_problem(d.path()), "sig.yaml", reg, {}, d.path()); });
  EXPECT_NE(e.find("sig.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("a.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the declared bounds"), std::string::npos) << e;
  write(d, "a.csv", "t,v\n0,0\n10,20\n");
  const auto e2 =
      error_of([&] { Problem::load_string(signal_problem(d.path(), ", colour: red"), "sig.yaml", reg, {}, d.path()); });
  EXPECT_NE(e2.find("colour"), std::string::npos) << e2;
  auto text = edit(signal_problem(d.path()), "type: signal, signal: speed}", "type: signal, signal: sped}");
  const auto e3 = error_of([&] { Problem::load_string(text, "sig.yaml", reg, {}, d.path()); });
  EXPECT_NE(e3.find("did you mean 'speed'"), std::string::npos) << e3;
}

}  // namespace
}  // namespace mdp::test

namespace mdp::test {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

// The EV cabin's `mdp simulate --csv` contract (issue 26): one column per name, in this order; row
// k holds step k's start state, its held v_car, its action, the reward and terms, the infos.
TEST(Signals, EvSimulateCsvColumns) {
  if (sanitized()) GTEST_SKIP() << "runs the mdp binary";
  TempDir d("ev-csv");
  const auto csv = d / "ev.csv";
  const auto r = run_mdp(
      "simulate " + (source_dir() / "examples/cabin/ev.yaml").string() +
      " --controller constant:v_i=67,T_i=46.75,A_r=0.5,u_def=1,dehum=1 --scenario 2 --steps 40 --csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::stringstream text(read_file(csv));
  std::string line;
  std::getline(text, line);
  EXPECT_EQ(
      line,
      "step,time_s,T_c,T_m,T_g,W_c,T_amb,RH_amb,I_sol,n_occ,v_car,v_i,T_i,A_r,u_def,dehum,reward,r_comfort,"
      "r_energy,r_fog,Q_cs,Q_cl,Q_hh,COP_h,COP_c,P_hvac,P_def,E,T_e,comfort,fog_margin,fogged,fog_risk,range_rate");
  const auto names = split(line);
  auto col = [&](const std::vector<std::string>& row, const std::string& n) {
    return std::stod(row[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())]);
  };
  int rows = 0;
  while (std::getline(text, line)) {
    const auto row = split(line);
    ASSERT_EQ(row.size(), names.size());
    EXPECT_NEAR(col(row, "E"), col(row, "P_hvac") + 2.0 * col(row, "v_i") + col(row, "P_def"), 1e-9);
    EXPECT_NEAR(col(row, "r_energy"), -col(row, "E") / 10000.0, 1e-12);
    EXPECT_NEAR(col(row, "reward"), col(row, "r_comfort") + col(row, "r_energy") + col(row, "r_fog"), 1e-12);
    EXPECT_EQ(col(row, "P_def"), col(row, "T_g") < 40 ? 2470.0 : 0.0);  // the start state's thermostat
    EXPECT_GE(col(row, "v_car"), 0.0);
    ++rows;
  }
  EXPECT_EQ(rows, 40);
}

}  // namespace
}  // namespace mdp::test
