#pragma once
// ev.yaml with its glass-ambient conductance declared as an expression of the signals (issue 26).
#include <algorithm>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "cabin_fixture.hpp"

namespace ev_expression_test {
using cabin_test::example;
using cabin_test::read_text;

// ev.yaml with its speed and film-law lines replaced by `glass_ambient_conductance`.
inline std::string with_expression(const std::string& expr, double max) {
  std::string text = read_text(example("cabin/ev.yaml"));
  for (const char* key : {"  speed: v_car", "  glass_film_scale:", "  glass_film_a:", "  glass_film_b:"}) {
    const auto at = text.find(key);
    EXPECT_NE(at, std::string::npos) << key;
    text.erase(at, text.find('\n', at) + 1 - at);
  }
  const auto at = text.find("  glass_area:");
  text.insert(at, "  glass_ambient_conductance:\n    expr: \"" + expr + "\"\n    max: " + std::to_string(max) + "\n");
  return text;
}

struct Built {
  mdp::Registry reg;
  std::shared_ptr<const mdp::Problem> problem;
};

inline std::unique_ptr<Built> build(const std::string& text) {
  auto b = std::make_unique<Built>();
  mdp::register_all_plugins(b->reg);
  b->problem = mdp::Problem::load_string(text, "ev-expr.yaml", b->reg, {}, example("cabin"));
  return b;
}

}  // namespace ev_expression_test
