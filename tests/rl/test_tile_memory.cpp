// Tiles3-style index tables (`memory:` groups): with memory for every visited cell the learner is the
// dense coder's up to a permutation of the rows, bit for bit; collisions counted exactly as a direct
// count over the visited cells gives them; the declared memory bounds the weights; policies and
// checkpoints carry the table (no allocation per step: test_alloc.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/tile_memory.hpp"

namespace mdp::rl {
namespace {

// Mountain Car's coder (8 tilings of 9 x 9 position-velocity tiles, 3 throttle tiles) with `extra`
// in its group.
std::string mc_tiles(const std::string& extra) {
  return "solver.tiles=[{tilings: 8" + extra +
         ", variables: {position: {intervals: 8}, velocity: {intervals: 8}, throttle: {intervals: 2}}}]";
}

struct Learners {
  std::shared_ptr<const Problem> dense, table;
  LearningConfig dense_cfg, table_cfg;
};

Learners mountain_car_pair(const std::string& memory, std::vector<std::string> sets = {}) {
  auto a = sets, b = sets;
  a.push_back(mc_tiles(""));
  b.push_back(mc_tiles(", memory: " + memory));
  Learners l{test::mountain_car(a), test::mountain_car(b), {}, {}};
  l.dense_cfg = dynamic_cast<const TdSolver&>(*l.dense->make_solver()).config();
  l.table_cfg = dynamic_cast<const TdSolver&>(*l.table->make_solver()).config();
  return l;
}

TEST(TileMemory, LargeEnoughIsTheDenseCoderUpToARowPermutation) {
  // 648 state cells (8 tilings x 81) in a memory of 648 rows: every visited cell has its own row. A
  // nonzero initial weight makes unvisited rows matter too.
  for (auto algo : {TdAlgorithm::sarsa, TdAlgorithm::true_online_sarsa}) {
    auto l = mountain_car_pair("1944", {"solver.epsilon=0.1", "solver.initial_weight=-0.3", "horizon=1000"});
    TdLearner dense(*l.dense, l.dense_cfg.coder(*l.dense), l.dense_cfg.settings, algo);
    TdLearner table(*l.table, l.table_cfg.coder(*l.table), l.table_cfg.settings, algo);
    ASSERT_EQ(table.coder().size(), dense.coder().size());
    Rng s1(3), s2(3), r1(4), r2(4);
    Episode e1 = l.dense->make_episode(5), e2 = l.table->make_episode(5);
    std::vector<double> x0(2);
    for (int k = 0; k < 30; ++k) {
      l.dense->sample_start(s1, x0);
      const double a = dense.run_episode(e1, x0, 0.1, r1);
      l.table->sample_start(s2, x0);
      const double b = table.run_episode(e2, x0, 0.1, r2);
      ASSERT_EQ(a, b) << "episode " << k;
    }
    EXPECT_EQ(r1.state(), r2.state());
    EXPECT_EQ(dense.stats().steps, table.stats().steps);
    const auto counts = table.memory().counts();
    ASSERT_EQ(counts.size(), 1u);
    EXPECT_EQ(counts[0].collisions, 0u);
    EXPECT_GT(counts[0].stored, 100u);
    // Row of each cell: the dense coder's cell block (its state part) maps one to one onto the
    // table's (the key's row), with the same weights for every action, at visited and other states.
    std::map<std::uint64_t, std::uint64_t> row_of;
    std::set<std::uint64_t> rows;
    const auto& dc = dense.coder();
    const auto& tc = table.coder();
    std::vector<std::uint64_t> sd(8), st(8);
    Rng r(9);
    for (int k = 0; k < 3000; ++k) {
      const std::vector<double> x = {r.uniform(-1.2, 0.5), r.uniform(-0.07, 0.07)};
      dc.state_part(x, sd.data());
      tc.state_part(x, st.data());
      table.memory().find(st.data());
      for (std::size_t t = 0; t < 8; ++t) {
        const auto [it, fresh] = row_of.emplace(sd[t], st[t]);
        EXPECT_EQ(it->second, st[t]) << "one dense block, two rows";
        if (fresh && st[t] != tc.memory_layout()[0].base + counts[0].stored * 3) {
          EXPECT_TRUE(rows.insert(st[t]).second) << "two dense blocks, one row";
        }
        for (std::size_t a = 0; a < 3; ++a)
          EXPECT_EQ(dense.weights()[dc.feature(t, sd[t], a)], table.weights()[tc.feature(t, st[t], a)]);
      }
    }
    std::vector<double> q1(3), q2(3);
    dense.values(std::vector<double>{-0.5, 0.01}, q1);
    table.values(std::vector<double>{-0.5, 0.01}, q2);
    EXPECT_EQ(q1, q2);
  }
}

// The states the learner encodes in one episode at epsilon = 1 (its actions are then the generator's
// alone): the start, and every S' it bootstraps from.
void visited_states(const Problem& p, Episode& ep, std::span<const double> x0, Rng& rng,
                    std::vector<std::vector<double>>& out) {
  p.reset(ep, x0);
  if (ep.terminated) return;
  out.push_back(ep.x);
  rng.uniform();
  auto a = static_cast<std::size_t>(rng.below(p.actions().size()));
  for (;;) {
    const auto o = p.step(ep, a);
    if (o.terminated || o.absorbed) return;
    out.push_back(ep.x);
    rng.uniform();
    a = static_cast<std::size_t>(rng.below(p.actions().size()));
    if (o.truncated) return;
  }
}

TEST(TileMemory, CollisionsEqualADirectCountOverTheVisitedCells) {
  // 40 rows for 648 cells: the table fills within the first episode.
  auto l = mountain_car_pair("120", {"horizon=300"});
  TdLearner table(*l.table, l.table_cfg.coder(*l.table), l.table_cfg.settings, TdAlgorithm::sarsa);
  Rng s1(3), s2(3), r1(4), r2(4);
  Episode e1 = l.table->make_episode(5), e2 = l.table->make_episode(5);
  std::vector<double> x0(2);
  std::vector<std::vector<double>> visited;
  for (int k = 0; k < 6; ++k) {
    l.table->sample_start(s1, x0);
    table.run_episode(e1, x0, 1.0, r1);
    l.table->sample_start(s2, x0);
    visited_states(*l.table, e2, x0, r2, visited);
  }
  ASSERT_EQ(r1.state(), r2.state());  // the replay drew what the learner drew
  // First come, first stored, up to 40 cells; every lookup of any other cell is a collision.
  const auto& tc = table.coder();
  std::set<std::uint64_t> stored;
  std::uint64_t lookups = 0, collisions = 0;
  std::vector<std::uint64_t> sp(8);
  for (const auto& x : visited) {
    tc.state_part(x, sp.data());
    for (auto key : sp) {
      ++lookups;
      if (stored.count(key)) continue;
      if (stored.size() < 40)
        stored.insert(key);
      else
        ++collisions;
    }
  }
  const auto c = table.memory().counts().at(0);
  EXPECT_EQ(c.rows, 40u);
  EXPECT_EQ(c.stored, 40u);
  EXPECT_EQ(c.lookups, lookups);
  EXPECT_EQ(c.collisions, collisions);
  EXPECT_GT(collisions, 500u);  // the small memory does collide
}

TEST(TileMemory, DeclaredMemoryBoundsTheWeightsAndEveryIndex) {
  // 100 weights hold 33 rows of 3 cells: 99 weights; every feature of every state stays below them.
  auto p = test::mountain_car({mc_tiles(", memory: 100")});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  TdLearner l(*p, cfg.coder(*p), cfg.settings, TdAlgorithm::sarsa);
  EXPECT_EQ(l.coder().size(), 99u);
  EXPECT_EQ(l.weights().size(), 99u);
  TileMemory m(l.coder());
  std::vector<std::uint64_t> sp(8);
  std::vector<TileCoder::Index> f(8);
  Rng r(2);
  for (int k = 0; k < 2000; ++k) {
    const std::vector<double> x = {r.uniform(-1.2, 0.5), r.uniform(-0.07, 0.07)};
    l.coder().state_part(x, sp.data());
    m.assign(sp.data());
    for (std::size_t a = 0; a < 3; ++a) {
      l.coder().features(sp.data(), a, f.data());
      for (auto i : f) ASSERT_LT(i, 99u);
    }
  }
  EXPECT_EQ(m.counts()[0].stored, 33u);
  // Two groups: each its own memory after the other's.
  auto two =
      test::mountain_car({"solver.tiles=[{tilings: 4, memory: 60, variables: {position: {intervals: 8}, "
                          "throttle: {intervals: 2}}}, {tilings: 4, memory: 31, variables: {velocity: "
                          "{intervals: 8}, throttle: {intervals: 2}}}]"});
  const auto solver2 = two->make_solver();
  const auto& cfg2 = dynamic_cast<const TdSolver&>(*solver2).config();
  const TileCoder c2 = cfg2.coder(*two);
  EXPECT_EQ(c2.size(), 60u + 30u);
  ASSERT_EQ(c2.memory_layout().size(), 2u);
  EXPECT_EQ(c2.memory_layout()[1].base, 60u);
}

TEST(TileMemory, BadDeclarationsNameTheField) {
  auto expect_error = [](const std::string& extra, const std::string& what) {
    try {
      test::mountain_car({mc_tiles(extra)});
      ADD_FAILURE() << extra;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(", memory: 5", "solver.tiles.0.memory");  // under a row of 3 cells per tiling
  expect_error(", memory: 5", "at least 24 weights (8 rows of 3 action cells)");
  expect_error(", hash: 64, memory: 600", "not both");
  expect_error(", memory: -1", "solver.tiles.0.memory");
}

TEST(TileMemory, PoliciesAndCheckpointsCarryTheTable) {
  auto p = test::mountain_car({mc_tiles(", memory: 300"), "horizon=300"});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  TdLearner l(*p, cfg.coder(*p), cfg.settings, TdAlgorithm::sarsa);
  Rng s(1), r(2);
  Episode ep = p->make_episode(3);
  std::vector<double> x0(2);
  for (int k = 0; k < 5; ++k) {
    p->sample_start(s, x0);
    l.run_episode(ep, x0, 0.2, r);
  }
  ASSERT_GT(l.memory().counts()[0].stored, 0u);
  auto q = std::make_shared<const QFunction>(QFunction{l.coder(), l.weights(), {}, FeatureScope::of(*p), l.memory()});
  const std::string bytes = policy_bytes(*p, *q, "test");
  auto back = std::make_shared<const QFunction>(parse_policy(*p, bytes, "policy.bin"));
  GreedyPolicy a(q), b(back);
  Rng x(4);
  std::vector<double> q1(3), q2(3);
  for (int k = 0; k < 500; ++k) {
    const std::vector<double> y = {x.uniform(-1.2, 0.5), x.uniform(-0.07, 0.07)};
    ASSERT_EQ(a.act_state(y), b.act_state(y));
    l.values(y, q1);  // the learner's values are the policy's
    std::vector<std::uint64_t> sp(8);
    back->coder.state_part(y, sp.data());
    back->memory.find(sp.data());
    action_values(back->coder, sp.data(), back->weights.data(), q2.data());
    ASSERT_EQ(q1, q2);
  }
  const auto c1 = l.memory().counts()[0], c2 = back->memory.counts()[0];
  EXPECT_EQ(c1.stored, c2.stored);
  EXPECT_EQ(c1.lookups, c2.lookups);
  // A policy whose table is missing is refused with the file's name.
  EXPECT_THROW(GreedyPolicy(std::make_shared<const QFunction>(QFunction{l.coder(), l.weights(), {}, {}, {}})), Error);
  // Checkpoint bytes keep it; a truncated table is an error naming the file.
  Checkpoint c;
  c.weights = l.weights();
  BinaryWriter w;
  l.memory().write(w);
  c.memory = w.bytes();
  const auto parsed = parse_checkpoint(checkpoint_bytes(c), "ck.bin", l.weights().size());
  EXPECT_EQ(parsed.memory, c.memory);
  BinaryReader br(std::string_view(c.memory).substr(0, c.memory.size() - 8), "ck.bin");
  EXPECT_THROW(TileMemory::read(br, l.coder()), Error);
}

TEST(TileMemory, ResumedTrainingEndsByteIdentical) {
  // The checkpoint carries the table: a run stopped at episode 15 (checkpoint at 10) and resumed
  // writes the uninterrupted run's policy, learning curve and tile_memory.csv.
  auto p = test::mountain_car({mc_tiles(", memory: 600"), "solver.episodes=30", "solver.epsilon=0.1"});
  const auto full = test::temp_dir("tmfull"), part = test::temp_dir("tmpart");
  auto o = test::train_options(2);
  o.checkpoint_every = 10;
  train_to_dir(*p, full, o);
  auto k = o;
  k.progress = [](long done, long, const std::string&) {
    if (done == 15) throw std::runtime_error("simulated crash");
  };
  EXPECT_THROW(train_to_dir(*p, part, k), std::runtime_error);
  EXPECT_EQ(parse_checkpoint(read_file(part / "checkpoint.bin"), "ck", 600).version, 3u);
  auto c = o;
  c.resume = true;
  train_to_dir(*p, part, c);
  for (const char* f : {"policy.bin", "learning_curve.csv", "tile_memory.csv"})
    EXPECT_EQ(read_file(full / f), read_file(part / f)) << f;
  const std::string csv = read_file(full / "tile_memory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "episode,env_steps,group,memory,rows,stored,lookups,collisions");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header, episodes 10, 20, 30
}

}  // namespace
}  // namespace mdp::rl
