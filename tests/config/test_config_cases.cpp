// Issue 7, item 6: every malformed problem file in cases/ is rejected by `mdp validate` with a
// non-zero exit and the message "FILE:LINE:COL: key.path: ..." (or "--set ...: ...") that its
// header states; nothing is silently defaulted. The cases are written by make_cases.py, which
// computes each expected position from the edit it made, not from the program.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

namespace {

const std::filesystem::path kCases = std::filesystem::path(MDP_SOURCE_DIR) / "tests/config/cases";

std::vector<std::string> case_names() {
  std::vector<std::string> out;
  std::stringstream ss(MDP_CONFIG_CASES);
  std::string n;
  while (std::getline(ss, n, ',')) out.push_back(n);
  return out;
}

struct Case {
  std::string expect;
  std::vector<std::string> sets;
};

Case read_case(const std::filesystem::path& file) {
  Case c;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {
    if (line.rfind("# expect: ", 0) == 0) c.expect = line.substr(10);
    if (line.rfind("# set: ", 0) == 0) c.sets.push_back(line.substr(7));
  }
  return c;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::pair<int, std::string> run(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen((command + " 2>&1").c_str(), "r"), ::pclose);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  const int st = ::pclose(pipe.release());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string regex_escape(const std::string& s) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(s, special, R"(\$&)");
}

// "LINE:COL: rest" (either may be *) or "--set ...": the expected start of the message, as a regex.
std::string expected_pattern(const std::string& file, const std::string& expect) {
  if (expect.rfind("--set", 0) == 0) return "error: " + regex_escape(expect);
  static const std::regex pos(R"(^(\d+|\*):(\d+|\*): (.*)$)");
  std::smatch m;
  if (!std::regex_match(expect, m, pos)) return "<malformed expect line>";
  auto num = [](const std::string& s) { return s == "*" ? std::string(R"(\d+)") : s; };
  return "error: " + regex_escape(file) + ":" + num(m[1]) + ":" + num(m[2]) + ": " + regex_escape(m[3]);
}

class MalformedProblem : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(MalformedProblem, IsRejectedWithPositionAndKey) {
  const auto file = (kCases / GetParam()).string();
  const Case c = read_case(file);
  ASSERT_FALSE(c.expect.empty()) << file << " has no '# expect:' line";
  // Positions are exact except for YAML syntax errors, where the parser chooses the column.
  if (c.expect.find('*') != std::string::npos && c.expect.find("*") < c.expect.find(": ")) {
    EXPECT_NE(c.expect.find("YAML syntax error"), std::string::npos)
        << "only syntax errors may leave the position open";
  }
  // A key path follows the position: "LINE:COL: key.path: ..." (or a document-level message).
  std::string cmd = std::string("'") + MDP_BINARY + "' validate " + quote(file);
  for (const auto& s : c.sets) cmd += " --set " + quote(s);
  const auto [status, output] = run(cmd);
  EXPECT_EQ(status, 2) << "exit status (2: a reported error; anything else: a crash or no error)\n" << output;
  std::string pattern = expected_pattern(file, c.expect);
  // A YAML syntax error may be noticed on the line after the marked one (a plain scalar can
  // continue there): accept either.
  static const std::regex syntax_line(R"(^(\d+):\*: YAML syntax error)");
  std::smatch m;
  if (std::regex_search(c.expect, m, syntax_line)) {
    const int line = std::stoi(m[1]);
    pattern = "error: " + regex_escape(file) + ":(" + std::to_string(line) + "|" + std::to_string(line + 1) +
              R"():\d+: YAML syntax error)";
  }
  EXPECT_TRUE(std::regex_search(output, std::regex("^" + pattern)))
      << "expected: " << pattern << "\ngot:      " << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << "one line of error, nothing else:\n" << output;
}

TEST(MalformedProblems, AtLeastFiftyCases) { EXPECT_GE(case_names().size(), 50u); }

INSTANTIATE_TEST_SUITE_P(Cases, MalformedProblem, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = std::filesystem::path(i.param).stem().string();
                           for (auto& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });
