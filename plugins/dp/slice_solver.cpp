#include "mdp/dp/slice_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/parallel.hpp"

namespace mdp::dp {
namespace {

constexpr std::size_t kChunk = 256;  // grid points per parallel work item

int workers_for(int threads) { return threads <= 0 ? hardware_threads() : threads; }

}  // namespace

SliceSolver::SliceSolver(const Layout& layout) : layout_(&layout) {}

void SliceSolver::tabulate(Table& table, int length, std::span<const double> constants, int threads) {
  const Layout& L = *layout_;
  const Problem& p = L.problem();
  const std::size_t G = L.grid_size(), A = p.actions().size(), d = L.axes();
  table.length = length;
  table.base.resize(G * A);
  table.frac.resize(G * A * d);
  table.reward.resize(G * A);
  const int workers = workers_for(threads);
  while (episodes_.size() < static_cast<std::size_t>(workers)) episodes_.push_back(p.make_episode(p.solver_seed()));
  xs_.resize(std::max(xs_.size(), static_cast<std::size_t>(workers)), std::vector<double>(p.state_space().size()));
  steps_.assign(static_cast<std::size_t>(workers), 0);
  const auto& cdims = L.constant_dims();
  const std::size_t chunks = (G + kChunk - 1) / kChunk;
  parallel_for(chunks, workers, [&](std::size_t chunk, int w) {
    Episode& ep = episodes_[static_cast<std::size_t>(w)];
    auto& x = xs_[static_cast<std::size_t>(w)];
    for (std::size_t c = 0; c < cdims.size(); ++c) x[cdims[c]] = constants[c];
    long n = 0;
    for (std::size_t g = chunk * kChunk; g < std::min(G, (chunk + 1) * kChunk); ++g) {
      L.grid_point(g, x);
      for (std::size_t a = 0; a < A; ++a) {
        const std::size_t ga = g * A + a;
        ep.rng.reseed(derive_seed(p.solver_seed(), ga));  // deterministic per entry (the model may draw)
        p.reset(ep, x);
        double r = 0.0;
        int j = 0;
        for (; j < length && !ep.terminated; ++j) r += L.gamma_pow(j) * p.step(ep, a).reward;
        n += j;
        table.reward[ga] = r;
        if (ep.terminated) {
          table.base[ga] = kTerminal;
        } else if (ep.absorbed) {
          table.base[ga] = kAbsorbed;
        } else {
          for (std::size_t c = 0; c < cdims.size(); ++c)
            if (ep.x[cdims[c]] != constants[c])
              throw Error(fmt::format(
                  "dynamic-programming: state variable '{}' changed from {} to {} over {} steps; only variables that "
                  "stay constant over an episode may be left out of solver.grid",
                  p.state_space()[cdims[c]].name, constants[c], ep.x[cdims[c]], j));
          double f[kMaxAxes];
          table.base[ga] = L.locate(ep.x, f);
          for (std::size_t i = 0; i < d; ++i) table.frac[ga * d + i] = static_cast<float>(f[i]);
        }
      }
    }
    steps_[static_cast<std::size_t>(w)] += n;
  });
  for (long s : steps_) model_steps_ += s;
}

void SliceSolver::solve(std::span<const double> constants, SliceValues& out, int threads) {
  const Layout& L = *layout_;
  const std::size_t G = L.grid_size(), A = L.problem().actions().size(), d = L.axes();
  const int K = L.stages();
  const int full = L.options().hold, last = L.stage_start(K) - L.stage_start(K - 1);
  tabulate(tables_[0], full, constants, threads);
  if (last != full) tabulate(tables_[1], last, constants, threads);
  out.constants.assign(constants.begin(), constants.end());
  out.V.resize(static_cast<std::size_t>(K) * G);
  const std::size_t chunks = (G + kChunk - 1) / kChunk;
  for (int k = K - 1; k >= 0; --k) {
    const int len = L.stage_start(k + 1) - L.stage_start(k);
    const Table& T = table_for(len);
    const double gl = L.gamma_pow(len), absorbed = L.absorbed_value(k + 1);
    const double* next = k + 1 < K ? out.V.data() + static_cast<std::size_t>(k + 1) * G : nullptr;
    double* V = out.V.data() + static_cast<std::size_t>(k) * G;
    parallel_for(chunks, workers_for(threads), [&](std::size_t chunk, int) {
      for (std::size_t g = chunk * kChunk; g < std::min(G, (chunk + 1) * kChunk); ++g) {
        double best = -std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < A; ++a) {
          const std::size_t ga = g * A + a;
          const std::uint32_t b = T.base[ga];
          double cont = 0.0;
          if (b == kAbsorbed)
            cont = absorbed;
          else if (b != kTerminal && next)
            cont = L.interpolate(next, b, &T.frac[ga * d]);
          best = std::max(best, T.reward[ga] + gl * cont);
        }
        V[g] = best;
      }
    });
  }
}

}  // namespace mdp::dp
