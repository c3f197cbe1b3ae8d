// Micro-benchmark: exact ZOH stepping of the paper's 3-node cabin (2 dynamic nodes).
#include "mdp/models/equivalent_temperature.hpp"
#include "mdp/models/thermal_network.hpp"

#include <benchmark/benchmark.h>

#include <array>

namespace {

using namespace mdp::models;

ThermalNetwork paper_cabin() {
  ThermalNetworkSpec s;
  s.add_dynamic_node("cabin", 2.5 * 1.2 * 1005.0 * 8.0)
      .add_dynamic_node("mass", 450.0 * 0.02 * 7850.0)
      .add_boundary_node("ambient")
      .add_conductance("cabin", "ambient", 5.741626794 * 4.0)
      .add_conductance("cabin", "mass", 75.0 * 1.08)
      .add_heat_source("cabin", 270.0)
      .add_port("vent", "cabin", "ambient");
  return ThermalNetwork(std::move(s));
}

void BM_ZohStepPaperCabin(benchmark::State& state) {
  const ZohStepper zoh(paper_cabin(), 2.0, {{1.0}, {25.0}, {50.0}, {100.0}});
  const std::size_t k = zoh.flow_index(std::array<double, 1>{50.0});
  std::array<double, 2> x{45.0, 45.0};
  const double t_amb = 20.0, t_vent = 7.0;
  for (auto _ : state) {
    zoh.step(k, x.data(), &t_amb, &t_vent, x.data());
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ZohStepPaperCabin);

void BM_ZohStepWithInputsAndEt(benchmark::State& state) {
  const ZohStepper zoh(paper_cabin(), 2.0, {{1.0}, {25.0}, {50.0}, {100.0}});
  const std::size_t k = zoh.flow_index(std::array<double, 1>{50.0});
  const EquivalentTemperatureModel et;
  std::array<double, 2> x{45.0, 45.0};
  const std::array<double, 1> amb{20.0};
  const std::array<PortInput, 1> port{{{50.0, 7.0, 0.5}}};
  const Inputs u{amb, port};
  for (auto _ : state) {
    zoh.step(k, x.data(), u, x.data());
    double te = et(x[0], x[1], 50.0);
    double qh = zoh.network().heat_pump_power_unchecked(0, x.data(), u);
    benchmark::DoNotOptimize(te);
    benchmark::DoNotOptimize(qh);
    benchmark::DoNotOptimize(x);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ZohStepWithInputsAndEt);

void BM_Rk4PaperCabin(benchmark::State& state) {
  const ThermalNetwork net = paper_cabin();
  std::vector<double> x{45.0, 45.0};
  const std::array<double, 1> amb{20.0};
  const std::array<PortInput, 1> port{{{50.0, 7.0, 0.5}}};
  const Inputs u{amb, port};
  for (auto _ : state) {
    x = rk4_integrate(net, x, u, 2.0, 1);
    benchmark::DoNotOptimize(x);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Rk4PaperCabin);

}  // namespace

BENCHMARK_MAIN();
