// The two-zone example's closed-form steady state, and the errors bad network YAML gives.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <regex>

#include "cabin_fixture.hpp"
#include "mdp/error.hpp"

using namespace cabin_test;

TEST(TwoZoneCabin, ConstantActionConvergesToTheClosedFormEquilibrium) {
  auto P = load(example("cabin/two-zone.yaml"));
  ASSERT_EQ(P.transition().network().dynamic_node_count(), 3u);
  // Constants as in two-zone.yaml; ports blow into front/rear, A_r = 1 (no fresh air enters the balance).
  const double Gfa = 13.78, Gra = 9.19, Gfm = 48.6, Grm = 32.4, Gfr = 1 / 0.025, Qf = 220, Qr = 50;
  const double Ta = 8.0, vf = 50, Tf_vent = 60, vr = 1, Tr_vent = 33.5;
  const double If = 1.2 * 1005 * vf / 1000, Ir = 1.2 * 1005 * vr / 1000;
  // Rest balances, M [Tf, Tr, Tm] = r:
  //   front: If(Tfv - Tf) + Qf + Gfa(Ta - Tf) + Gfm(Tm - Tf) + Gfr(Tr - Tf) = 0
  //   rear:  Ir(Trv - Tr) + Qr + Gra(Ta - Tr) + Grm(Tm - Tr) + Gfr(Tf - Tr) = 0
  //   mass:  Gfm(Tf - Tm) + Grm(Tr - Tm) = 0
  double M[3][4] = {{If + Gfa + Gfm + Gfr, -Gfr, -Gfm, If * Tf_vent + Qf + Gfa * Ta},
                    {-Gfr, Ir + Gra + Grm + Gfr, -Grm, Ir * Tr_vent + Qr + Gra * Ta},
                    {-Gfm, -Grm, Gfm + Grm, 0.0}};
  for (int c = 0; c < 3; ++c)  // Gauss-Jordan (the matrix is diagonally dominant: no pivoting needed)
    for (int r = 0; r < 3; ++r)
      if (r != c) {
        const double f = M[r][c] / M[c][c];
        for (int j = 0; j < 4; ++j) M[r][j] -= f * M[c][j];
      }
  const double want[3] = {M[0][3] / M[0][0], M[1][3] / M[1][1], M[2][3] / M[2][2]};
  auto ep = P->make_episode(1);
  P->reset(ep, std::vector<double>{20, 20, 20, Ta});
  const std::size_t a = action(*P, {vf, Tf_vent, vr, Tr_vent, 1});
  const std::array<double, 2> flows{vf, vr};
  const double slow = P.transition().network().time_constants(flows).back();
  for (long s = 0; s < static_cast<long>(30 * slow / P->dt()); ++s) P->step(ep, a);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ep.x[static_cast<std::size_t>(i)], want[i], 1e-6) << "node " << i;
  // Per-port heat-pump power and its total.
  const auto& in = P->info_names();
  const double qf = If * (Tf_vent - ep.prev[0]), qr = Ir * (Tr_vent - ep.prev[1]);
  EXPECT_NEAR(ep.info[index_of(in, "Q_h_front")], qf, 1e-9);
  EXPECT_NEAR(ep.info[index_of(in, "Q_h_rear")], qr, 1e-9);
  EXPECT_NEAR(ep.info[index_of(in, "Q_h")], qf + qr, 1e-9);
  EXPECT_NEAR(ep.reward_info[index_of(P->reward_info_names(), "hvac_power")], std::fabs(qf) + std::fabs(qr), 1e-9);
}

TEST(TwoZoneCabin, ComfortIsTheMeanOverZones) {
  auto P = load(example("cabin/two-zone.yaml"));
  auto ep = P->make_episode(1);
  P->reset(ep, std::vector<double>{24, 40, 24, 20});  // front comfortable, rear hot (still air)
  P->step(ep, action(*P, {1, 33.5, 1, 33.5, 1}));
  EXPECT_EQ(ep.reward_info[index_of(P->reward_info_names(), "comfort")], 0.5);
  EXPECT_EQ(ep.terms[0], -0.5);
}

namespace {

// Replaces `from` (which must occur once) in paper.yaml and loads it; returns the error message.
std::string error_of(const std::string& from, const std::string& to) {
  std::string text = read_text(example("cabin/paper.yaml"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  try {
    load_text(text, "bad.yaml");
  } catch (const mdp::Error& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_error(const std::string& msg, const std::string& key, const std::string& words) {
  EXPECT_TRUE(std::regex_search(msg, std::regex("bad\\.yaml:[0-9]+:[0-9]+: "))) << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << msg;
  EXPECT_NE(msg.find(words), std::string::npos) << msg;
}

}  // namespace

TEST(NetworkYaml, ErrorsNamePositionAndKey) {
  expect_error(error_of("between: [cabin, mass]", "between: [cabin, masss]"), "transition.conductances.1.between",
               "unknown node 'masss'");
  expect_error(error_of("capacity: 70650", "capacity: -70650"), "transition.nodes.1.capacity", "");
  expect_error(error_of("conductance: 81}", "conductance: 81, resistance: 0.0123}"), "transition.conductances.1",
               "exactly one of 'conductance'");
  expect_error(error_of("flow: v_i, vent_temperature", "flow: v_x, vent_temperature"), "transition.ports.0.flow",
               "'v_x' is not an action dimension");
  expect_error(error_of("{name: solar, node: cabin", "{name: solar, node: roof"), "transition.heat_sources.0.node",
               "unknown node 'roof'");
  expect_error(error_of("state: T_m}", "state: T_q}"), "transition.nodes.1.state", "'T_q' is not a state variable");
  expect_error(error_of("air_volume: 2.5,", "air_volume: 2.5, capacity: 3,"), "transition.nodes.0", "exactly one of");
  expect_error(error_of("integrator: exact", "integrator: euler"), "transition.integrator", "");
  expect_error(error_of("energy_weight: 30000", "energy_weight: 30000\n  energy_wieght: 1"), "reward.energy_wieght",
               "");
  // A node with no conductance path to the ambient.
  expect_error(error_of("    - {between: [cabin, mass], conductance: 81}", ""), "transition.nodes", "invalid network");
}
