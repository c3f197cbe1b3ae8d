// Tunings and trainings started together on one shared, const Problem: what `mdp compare` does
// with its parallel pool (two of them tune the same controller, which reads a --set override). Each builds its
// controller or solver from the problem at the same moment; the problem must not be written (ThreadSanitizer, `make
// tsan`, reports any write) and every result must equal the same run made alone.
#include <gtest/gtest.h>

#include <barrier>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "../common/temp_dir.hpp"
#include "mdp/io.hpp"
#include "mdp/optim/tune.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::test {
namespace {

std::shared_ptr<const Problem> small_paper_problem(Registry& registry) {
  return Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry,
                       {parse_override("solver.episodes=20"), parse_override("solver.eval_every=10"),
                        parse_override("scenarios.test.count=4"), parse_override("scenarios.train.count=4"),
                        // read by every build of bang-bang-avg: it marked the shared override "used" each time
                        parse_override("controllers.bang-bang-avg.sensor=avg")});
}

optim::TuneOptions small_tuning() {
  optim::TuneOptions o;
  o.max_evals = 6;
  o.threads = 1;
  return o;
}

/// One job's outcome as bytes: tuned parameter values, or the trained policy file.
using Job = std::function<std::string(const Problem&, const std::filesystem::path& dir)>;

std::vector<Job> jobs() {
  auto tune = [](const std::string& name) -> Job {
    return [name](const Problem& p, const std::filesystem::path&) {
      const auto r = optim::tune_controller(p, name, small_tuning());
      std::string out;
      for (const auto& q : r.best) out += q.name + "=" + std::to_string(q.value) + ";";
      return out + std::to_string(r.train_after);
    };
  };
  auto train = [](std::uint64_t seed) -> Job {
    return [seed](const Problem& p, const std::filesystem::path& dir) {
      rl::TrainOptions o;
      o.seed = seed;
      o.threads = 1;
      const auto r = rl::train_to_dir(p, dir, o);
      return read_file(r.policy_file);
    };
  };
  return {tune("bang-bang-avg"), tune("bang-bang-avg"), tune("commercial-et"), train(1), train(2), tune("fuzzy-et")};
}

TEST(ConcurrentBuilds, TuningsAndTrainingsStartedTogetherMatchTheirRunsAlone) {
  Registry registry;
  register_all_plugins(registry);
  const auto problem = small_paper_problem(registry);
  const auto all = jobs();
  TempDir tmp("concurrent");

  std::vector<std::string> alone;
  for (std::size_t i = 0; i < all.size(); ++i) alone.push_back(all[i](*problem, tmp / ("alone" + std::to_string(i))));
  const std::string resolved = problem->resolved_yaml();

  std::vector<std::string> together(all.size());
  std::barrier start(static_cast<std::ptrdiff_t>(all.size()));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < all.size(); ++i)
    threads.emplace_back([&, i] {
      start.arrive_and_wait();  // every job builds from the problem at the same moment
      together[i] = all[i](*problem, tmp / ("together" + std::to_string(i)));
    });
  for (auto& t : threads) t.join();

  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(together[i], alone[i]) << "job " << i;
  EXPECT_EQ(problem->resolved_yaml(), resolved) << "building wrote into the loaded problem's configuration";
}

}  // namespace
}  // namespace mdp::test
