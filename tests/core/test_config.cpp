// ConfigNode: every accessor, defaults in the resolved tree, overrides, strictness, exact positions.
#include <gtest/gtest.h>

#include <fstream>

#include <fmt/format.h>

#include "mdp/config.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::error_of;

namespace {

ConfigNode load(const std::string& text, std::vector<Override> ov = {}) {
  return ConfigNode::load_string(text, "t.yaml", std::move(ov));
}

std::vector<Override> sets(std::initializer_list<const char*> s) {
  std::vector<Override> out;
  for (const char* a : s) out.push_back(parse_override(a));
  return out;
}

// The resolved tree as a YAML node.
YAML::Node resolved(const ConfigNode& n) { return YAML::Load(resolved_yaml(n.document())); }

}  // namespace

// ---- numbers ------------------------------------------------------------------------------------

TEST(ConfigNumber, ReadsValueAndRecordsIt) {
  auto n = load("a: 1.5\nb: -3e2\n");
  EXPECT_EQ(n.number("a"), 1.5);
  EXPECT_EQ(n.number("b"), -300.0);
  EXPECT_EQ(resolved(n)["a"].as<double>(), 1.5);
  EXPECT_EQ(resolved(n)["b"].as<double>(), -300.0);
  n.finish();
}

TEST(ConfigNumber, DefaultIsRecordedInResolvedTree) {
  auto n = load("a: 1\n");
  EXPECT_EQ(n.number("dt", 0.25), 0.25);
  EXPECT_EQ(n.integer("count", 7), 7);
  EXPECT_EQ(n.string("mode", "fast"), "fast");
  EXPECT_EQ(n.boolean("on", true), true);
  EXPECT_EQ(n.choice("kind", {"x", "y"}, std::string("y")), "y");
  EXPECT_EQ(n.strings("names", {"p", "q"}), (std::vector<std::string>{"p", "q"}));
  auto r = resolved(n);
  EXPECT_EQ(r["dt"].as<double>(), 0.25);
  EXPECT_EQ(r["count"].as<int>(), 7);
  EXPECT_EQ(r["mode"].as<std::string>(), "fast");
  EXPECT_EQ(r["on"].as<bool>(), true);
  EXPECT_EQ(r["kind"].as<std::string>(), "y");
  EXPECT_EQ(r["names"][1].as<std::string>(), "q");
  EXPECT_FALSE(r["a"].IsDefined());  // not read yet: not in the resolved tree
}

TEST(ConfigNumber, DefaultsInsideAbsentSectionsAreRecorded) {
  auto n = load("a: 1\n");
  auto s = n.optional_child("scenarios").optional_child("test");
  EXPECT_EQ(s.integer("count", 200), 200);
  EXPECT_EQ(resolved(n)["scenarios"]["test"]["count"].as<int>(), 200);
}

TEST(ConfigNumber, MissingKeyNamesKeyAndMapPosition) {
  auto n = load("x: 1\nsec:\n  a: 1\n");
  EXPECT_EQ(error_of([&] { n.child("sec").number("b"); }), "t.yaml:3:3: sec.b: missing key 'b'");
}

TEST(ConfigNumber, WrongTypesAreErrorsWithExactPosition) {
  auto n = load("a: abc\nb: [1, 2]\nc: {x: 1}\nd: '12'\n");
  EXPECT_EQ(error_of([&] { n.number("a"); }), "t.yaml:1:4: a: expected a number, got 'abc'");
  EXPECT_EQ(error_of([&] { n.number("b"); }), "t.yaml:2:4: b: expected a number, got a list");
  EXPECT_EQ(error_of([&] { n.number("c"); }), "t.yaml:3:4: c: expected a number, got a map");
}

TEST(ConfigNumber, NonFiniteValuesAreRejected) {
  for (const char* v : {".nan", ".NaN", ".NAN", ".inf", ".Inf", "-.inf", "+.inf", "-.Inf"}) {
    auto n = load(std::string("w: ") + v + "\n");
    EXPECT_EQ(error_of([&] { n.number("w"); }),
              std::string("t.yaml:1:4: w: non-finite number '") + v + "' is not allowed")
        << v;
    EXPECT_EQ(error_of([&] { n.number("w", 1.0); }).find("non-finite"), 15u) << v;
    EXPECT_NE(error_of([&] { n.integer("w", 1); }).find("non-finite"), std::string::npos) << v;
  }
  auto l = load("v: [1, .nan]\n");
  EXPECT_EQ(error_of([&] { l.numbers("v"); }), "t.yaml:1:8: v.1: non-finite number '.nan' is not allowed");
  // A number too large for a double is not silently infinity.
  auto big = load("w: 1e999\n");
  EXPECT_NE(error_of([&] { big.number("w"); }).find("t.yaml:1:4: w: expected a number"), std::string::npos);
}

TEST(ConfigNumber, RangesAreChecked) {
  auto n = load("a: 1.5\nb: 0\nc: -1\n");
  EXPECT_EQ(error_of([&] { n.number("a", Range::unit()); }), "t.yaml:1:4: a: 1.5 is out of range [0, 1]");
  EXPECT_EQ(error_of([&] { n.number("b", Range::positive()); }), "t.yaml:2:4: b: 0 is out of range (0, inf]");
  EXPECT_EQ(error_of([&] { n.number("c", 5.0, Range::at_least(0)); }), "t.yaml:3:4: c: -1 is out of range [0, inf]");
  EXPECT_EQ(n.number("b", Range::at_least(0)), 0.0);
  EXPECT_TRUE(Range::unit().contains(0) && Range::unit().contains(1) && !Range::unit().contains(1.0000001));
  EXPECT_FALSE(Range::positive().contains(0));
}

TEST(ConfigInteger, IntegersOnly) {
  auto n = load("a: 3\nb: 3.5\nc: 1e3\nd: -2\n");
  EXPECT_EQ(n.integer("a"), 3);
  EXPECT_EQ(error_of([&] { n.integer("b"); }), "t.yaml:2:4: b: expected an integer, got 3.5");
  EXPECT_EQ(n.integer("c"), 1000);
  EXPECT_EQ(error_of([&] { n.integer("d", Range{1, 10}); }), "t.yaml:4:4: d: -2 is out of range [1, 10]");
  EXPECT_EQ(resolved(n)["a"].as<std::string>(), "3");  // recorded as an integer, not 3.0
}

// ---- strings, choices, booleans, lists ----------------------------------------------------------

TEST(ConfigString, ScalarsOnly) {
  auto n = load("a: hello\nb: [x]\nc: 12\n");
  EXPECT_EQ(n.string("a"), "hello");
  EXPECT_EQ(n.string("c"), "12");
  EXPECT_EQ(error_of([&] { n.string("b"); }), "t.yaml:2:4: b: expected a string, got a list");
  EXPECT_EQ(error_of([&] { n.string("z"); }), "t.yaml:1:1: z: missing key 'z'");
}

TEST(ConfigChoice, ListsTheChoicesAndSuggests) {
  auto n = load("integrator: rk5\n");
  EXPECT_EQ(error_of([&] {
              n.choice("integrator", {"exact", "rk4"});
            }),
            "t.yaml:1:13: integrator: 'rk5' is not one of: exact, rk4 (did you mean 'rk4'?)");
  auto ok = load("integrator: exact\n");
  EXPECT_EQ(ok.choice("integrator", {"exact", "rk4"}, std::string("rk4")), "exact");
}

TEST(ConfigBoolean, TrueFalseOnly) {
  auto n = load("a: true\nb: false\nc: maybe\nd: [1]\n");
  EXPECT_TRUE(n.boolean("a"));
  EXPECT_FALSE(n.boolean("b", true));
  EXPECT_EQ(error_of([&] { n.boolean("c"); }), "t.yaml:3:4: c: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of([&] { n.boolean("d"); }), "t.yaml:4:4: d: expected true or false, got a list");
}

TEST(ConfigLists, NumbersAndStrings) {
  auto n = load("v: [1, 2.5, -3]\ns: [a, b]\nbad: [1, x]\nbads: [a, [b]]\nnot: 5\n");
  EXPECT_EQ(n.numbers("v"), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(n.strings("s"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(error_of([&] { n.numbers("bad"); }), "t.yaml:3:10: bad.1: expected a number, got 'x'");
  EXPECT_EQ(error_of([&] { n.strings("bads"); }), "t.yaml:4:11: bads.1: expected a name, got a list");
  EXPECT_EQ(error_of([&] { n.numbers("not"); }), "t.yaml:5:6: not: expected a list of numbers, got 5");
  EXPECT_EQ(error_of([&] { n.numbers("v", Range{0, 2}); }), "t.yaml:1:8: v.1: 2.5 is out of range [0, 2]");
  auto r = resolved(n);
  EXPECT_EQ(r["v"].size(), 3u);
}

TEST(ConfigSections, ChildOptionalChildAndList) {
  auto n = load("sec: {a: 1}\nscalar: 3\nitems:\n  - {x: 1}\n  - {x: 2}\nempty: []\nmixed: [{x: 1}, 5]\n");
  EXPECT_EQ(n.child("sec").number("a"), 1.0);
  EXPECT_EQ(error_of([&] { n.child("nope"); }), "t.yaml:1:1: nope: missing section 'nope'");
  EXPECT_EQ(error_of([&] { n.child("scalar"); }), "t.yaml:2:9: scalar: expected a map of keys, got 3");
  EXPECT_EQ(error_of([&] { n.optional_child("scalar"); }), "t.yaml:2:9: scalar: expected a map of keys, got 3");
  auto absent = n.optional_child("absent");
  EXPECT_TRUE(absent.keys().empty());
  auto items = n.list("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].path(), "items.1");
  EXPECT_EQ(items[1].number("x"), 2.0);
  EXPECT_EQ(error_of([&] { n.list("empty"); }), "t.yaml:6:8: empty: the list must not be empty");
  EXPECT_TRUE(n.list("empty", true).empty());
  EXPECT_EQ(error_of([&] { n.list("mixed"); }), "t.yaml:7:17: mixed.1: expected a map of keys, got 5");
  EXPECT_EQ(error_of([&] { n.list("sec"); }), "t.yaml:1:6: sec: expected a list, got a map");
}

TEST(ConfigSections, ErrorsInAbsentSectionsPointAtTheParent) {
  auto n = load("a: 1\nsec:\n  b: 2\n");
  auto s = n.child("sec").optional_child("inner");
  EXPECT_EQ(error_of([&] { s.number("z"); }), "t.yaml:3:3: sec.inner.z: missing key 'z'");
}

TEST(ConfigSections, KeysInFileOrder) {
  auto n = load("z: 1\na: 2\nm: 3\n");
  EXPECT_EQ(n.keys(), (std::vector<std::string>{"z", "a", "m"}));
}

TEST(ConfigFile, ResolvedRelativeToTheDocument) {
  mdp::test::TempDir dir;
  std::ofstream(dir / "rules.fll") << "x";
  std::ofstream(dir / "p.yaml") << "rules: rules.fll\nmissing: nothere.fll\nempty: ''\n";
  auto n = ConfigNode::load_file(dir / "p.yaml");
  EXPECT_EQ(n.file("rules"), dir / "rules.fll");
  const std::string f = (dir / "p.yaml").string();
  EXPECT_EQ(error_of([&] { n.file("missing"); }),
            f + ":2:10: missing: file '" + (dir / "nothere.fll").string() + "' not found");
  EXPECT_EQ(error_of([&] { n.file("empty"); }), f + ":3:8: empty: expected a file name, got an empty string");
}

// ---- strictness ---------------------------------------------------------------------------------

TEST(ConfigStrict, UnknownKeysAreErrorsWithSuggestion) {
  auto n = load("horizon: 5\nhorizn: 6\n");
  n.integer("horizon");
  EXPECT_EQ(error_of([&] { n.finish(); }),
            "t.yaml:2:1: horizn: unknown key 'horizn' (did you mean 'horizon'?) (known keys here: horizon)");
  auto m = load("sec:\n  per_stp: 1\n");
  auto s = m.child("sec");
  s.number("per_step", -1.0);
  EXPECT_EQ(error_of([&] { s.finish(); }),
            "t.yaml:2:3: sec.per_stp: unknown key 'per_stp' (did you mean 'per_step'?) (known keys here: per_step)");
  auto far = load("zzz: 1\n");
  far.number("alpha", 1.0);
  EXPECT_EQ(error_of([&] { far.finish(); }), "t.yaml:1:1: zzz: unknown key 'zzz' (known keys here: alpha)");
}

TEST(ConfigStrict, DuplicateKeysAnywhere) {
  EXPECT_EQ(error_of([] { load("a: 1\nb: 2\na: 3\n"); }), "t.yaml:3:1: a: duplicate key 'a'");
  EXPECT_EQ(error_of([] { load("s:\n  - {x: 1, x: 2}\n"); }), "t.yaml:2:12: s.0.x: duplicate key 'x'");
  EXPECT_EQ(error_of([] { load("m: {p: {q: 1, q: 1}}\n"); }), "t.yaml:1:15: m.p.q: duplicate key 'q'");
}

TEST(ConfigStrict, KeyWithoutValueIsNotADefault) {
  auto n = load("dt:\nsec:\nname: ~\n");
  EXPECT_EQ(error_of([&] { n.number("dt", 1.0); }),
            "t.yaml:1:1: dt: has no value (give one, or leave the key out to use the default)");
  EXPECT_NE(error_of([&] { n.optional_child("sec"); }).find("sec: has no value"), std::string::npos);
  EXPECT_NE(error_of([&] { n.string("name"); }).find("t.yaml:3:1: name: has no value"), std::string::npos);
  EXPECT_TRUE(n.has("dt"));
}

TEST(ConfigStrict, SyntaxErrorsHavePositions) {
  EXPECT_EQ(error_of([] { load("a: [1, 2\nb: 3\n"); }).rfind("t.yaml:", 0), 0u);
  const auto e = error_of([] { load("a: 1\n b: 2\n"); });
  EXPECT_EQ(e.rfind("t.yaml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_EQ(error_of([] { load("a: {b: 1\n"); }).rfind("t.yaml:", 0), 0u);
}

TEST(ConfigStrict, DocumentMustBeOneMap) {
  EXPECT_NE(error_of([] { load(""); }).find("the document must be a map of keys, got nothing"), std::string::npos);
  EXPECT_NE(error_of([] { load("- 1\n- 2\n"); }).find("got a list"), std::string::npos);
  EXPECT_NE(error_of([] { load("just text\n"); }).find("got just text"), std::string::npos);
  EXPECT_EQ(error_of([] { load("a: 1\n---\nb: 2\n"); }),
            "t.yaml:3:1: a problem file holds one YAML document; a second one starts here");
  // yaml-cpp 0.7's LoadAll loops forever on these (issue #1040): errors, not hangs.
  for (const char* text : {"\"a\", b\n", "[a], b\n", "a: 1\n,\n", "{a: 1}, b\n"})
    EXPECT_NE(error_of([&] { load(text); }).rfind("t.yaml:", 0), std::string::npos) << text;
  EXPECT_NE(error_of([] { load("? [a]\n: 1\n"); }).find("keys must be plain names"), std::string::npos);
}

TEST(ConfigStrict, DeepNestingAndAliasCyclesAreErrorsNotCrashes) {
  const std::string deep_flow = "a: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_NE(error_of([&] { load(deep_flow); }).find("t.yaml:1:68: nested more than 64 levels deep"), std::string::npos);
  std::string deep_block = "a:\n";
  for (int i = 0; i < 2000; ++i) deep_block += "- ";
  deep_block += "x\n";
  EXPECT_NE(error_of([&] { load(deep_block); }).find("nesting too deep"), std::string::npos);
  std::string nested_maps;
  for (int i = 0; i < 70; ++i) nested_maps += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  nested_maps += std::string(70, ' ') + "k: 1\n";
  EXPECT_NE(error_of([&] { load(nested_maps); }).find("nested more than 64 levels"), std::string::npos);
  // An alias inside its own anchor: a cycle.
  EXPECT_NE(error_of([] { load("a: &x [1, *x]\n"); }).find("nested more than 64 levels"), std::string::npos);
  // A billion laughs: each level doubles the nodes visited.
  std::string laughs = "l0: &l0 [1, 1]\n";
  for (int i = 1; i < 40; ++i) laughs += fmt::format("l{}: &l{} [*l{}, *l{}]\n", i, i, i - 1, i - 1);
  EXPECT_NE(error_of([&] { load(laughs); }).find("more than 1000000 nodes"), std::string::npos);
  // Brackets inside quotes, comments and plain scalars do not count as nesting.
  const std::string b100(100, '['), c100(100, '{');
  auto ok = load(fmt::format("a: '{}'\nb: \"{}\" # {}\nc: x{}\n", b100, c100, b100, b100));
  EXPECT_EQ(ok.string("a"), std::string(100, '['));
  EXPECT_EQ(ok.string("c"), std::string("x").append(b100));
}

TEST(ConfigStrict, OversizedDocumentsAreRefused) {
  const std::string big(ConfigLimits::max_bytes + 1, ' ');
  EXPECT_NE(error_of([&] { load(big); }).find("more than the limit"), std::string::npos);
}

TEST(ConfigStrict, MissingAndIrregularFiles) {
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/nonexistent/p.yaml"); }), "/nonexistent/p.yaml: no such file");
  mdp::test::TempDir dir;
  EXPECT_EQ(error_of([&] { ConfigNode::load_file(dir.path()); }), dir.path().string() + ": not a regular file");
}

// ---- overrides ----------------------------------------------------------------------------------

TEST(ConfigOverride, ParsesAssignments) {
  auto o = parse_override("solver.episodes=50");
  EXPECT_EQ(o.path, "solver.episodes");
  EXPECT_EQ(o.text, "50");
  EXPECT_EQ(o.value.as<int>(), 50);
  EXPECT_TRUE(parse_override("a.b=[1, 2]").value.IsSequence());
  EXPECT_EQ(parse_override("name=x=y").value.as<std::string>(), "x=y");
  EXPECT_EQ(error_of([] { parse_override("novalue"); }), "--set novalue: expected key.path=value");
  EXPECT_EQ(error_of([] { parse_override("=3"); }), "--set =3: expected key.path=value");
  EXPECT_EQ(error_of([] { parse_override("a..b=3"); }), "--set a..b=3: empty segment in key path 'a..b'");
  EXPECT_EQ(error_of([] { parse_override("a.=3"); }), "--set a.=3: empty segment in key path 'a.'");
  EXPECT_EQ(error_of([] { parse_override("a="); }), "--set a=: missing value");
  EXPECT_EQ(error_of([] { parse_override("a=~"); }), "--set a=~: missing value");
  EXPECT_EQ(error_of([] { parse_override("a=[1,"); }).rfind("--set a=[1,: cannot parse value", 0), 0u);
  EXPECT_EQ(error_of([] { parse_override("a={x: 1, x: 2}"); }), "--set a={x: 1, x: 2}: a.x: duplicate key 'x'");
}

TEST(ConfigOverride, ReplacesValuesAndIsRecorded) {
  auto n = load("a: 1\nsec: {b: 2}\n", sets({"a=5", "sec.b=7", "sec.c=8"}));
  EXPECT_EQ(n.number("a"), 5.0);
  auto s = n.child("sec");
  EXPECT_EQ(s.number("b"), 7.0);
  EXPECT_EQ(s.number("c", 0.0), 8.0);  // an override may give a key the file leaves at its default
  EXPECT_EQ(resolved(n)["a"].as<double>(), 5.0);
  EXPECT_EQ(resolved(n)["sec"]["b"].as<double>(), 7.0);
  ConfigNode::check_overrides_used(n.document());
}

TEST(ConfigOverride, ListIndicesAddressListElements) {
  auto n = load("state:\n  - {name: x, min: 0, max: 1}\n  - {name: y, min: 0, max: 1}\n", sets({"state.1.max=9"}));
  auto l = n.list("state");
  EXPECT_EQ(l[0].number("max"), 1.0);
  EXPECT_EQ(l[1].number("max"), 9.0);
  ConfigNode::check_overrides_used(n.document());
  auto r = resolved(n);
  ASSERT_TRUE(r["state"].IsSequence()) << resolved_yaml(n.document());
  EXPECT_EQ(r["state"][1]["max"].as<double>(), 9.0);
}

TEST(ConfigOverride, ErrorsNameTheOverride) {
  auto n = load("a: 1\n", sets({"a=abc"}));
  EXPECT_EQ(error_of([&] { n.number("a"); }), "--set a=abc: a: expected a number, got 'abc'");
  auto m = load("a: 1\n", sets({"a=.inf"}));
  EXPECT_EQ(error_of([&] { m.number("a"); }), "--set a=.inf: a: non-finite number '.inf' is not allowed");
  auto r = load("a: 1\n", sets({"a=2"}));
  EXPECT_EQ(error_of([&] { r.number("a", Range::unit()); }), "--set a=2: a: 2 is out of range [0, 1]");
  // Errors inside a section given by an override point at the override, not at a file position.
  auto s = load("a: 1\n", sets({"sec={b: x}"}));
  EXPECT_EQ(error_of([&] { s.child("sec").number("b"); }), "--set sec={b: x}: sec.b: expected a number, got 'x'");
  auto u = load("a: 1\n", sets({"sec={b: 1, c: 2}"}));
  auto us = u.child("sec");
  us.number("b");
  EXPECT_EQ(error_of([&] { us.finish(); }).rfind("--set sec={b: 1, c: 2}: sec.c: unknown key 'c'", 0), 0u);
}

TEST(ConfigOverride, UnknownPathIsAnError) {
  auto n = load("horizon: 1\n", sets({"horizn=5"}));
  n.integer("horizon");
  EXPECT_EQ(error_of([&] { ConfigNode::check_overrides_used(n.document()); }),
            "--set horizn=5: no such key 'horizn' in t.yaml (did you mean 'horizon'?)");
  auto m = load("state: [{max: 1}]\n", sets({"state.3.max=2"}));
  m.list("state")[0].number("max");
  EXPECT_EQ(error_of([&] { ConfigNode::check_overrides_used(m.document()); }),
            "--set state.3.max=2: no such key 'state.3.max' in t.yaml (did you mean 'state.0.max'?)");
}

// ---- where() ------------------------------------------------------------------------------------

TEST(ConfigWhere, OneBasedLineAndColumn) {
  auto n = load("# comment\nsec:\n    deep:   42\nlist: [a,   b]\n");
  auto s = n.child("sec");
  EXPECT_EQ(s.where("deep"), "t.yaml:3:13");
  EXPECT_EQ(s.where(), "t.yaml:3:5");
  EXPECT_EQ(error_of([&] { s.fail("deep", "too deep"); }), "t.yaml:3:13: sec.deep: too deep");
  EXPECT_EQ(error_of([&] { s.fail("broken"); }), "t.yaml:3:5: sec: broken");
  EXPECT_EQ(error_of([&] { n.numbers("list"); }), "t.yaml:4:8: list.0: expected a number, got 'a'");
}
