#include "mdp/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include <yaml-cpp/eventhandler.h>

#include <fmt/format.h>

namespace mdp {
namespace {

std::string position(const std::string& file, const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return file;
  return fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1);
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool is_index(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

// yaml-cpp silently keeps duplicate keys; reject them, anywhere in the document. The walk is also
// where nesting depth and size are bounded: an alias may point at its own ancestor (a cycle) or
// repeat a large subtree many times, and both must be errors, not a stack overflow or a hang.
struct WalkBudget {
  std::size_t nodes = 0;
};

// `file` is the document's display name, or an override's "--set a=b" (then marks are not shown).
void check_duplicates(const YAML::Node& node, const std::string& file, const std::string& path, int depth,
                      WalkBudget& budget) {
  const bool marks = file.rfind("--set ", 0) != 0;
  auto position = [&](const std::string& f, const YAML::Mark& m) { return marks ? mdp::position(f, m) : f; };
  if (++budget.nodes > ConfigLimits::max_nodes)
    throw ConfigError(fmt::format("{}: the document has more than {} nodes (counting each use of an alias)",
                                  position(file, node.Mark()), ConfigLimits::max_nodes));
  if (depth > ConfigLimits::max_depth)
    throw ConfigError(fmt::format("{}: {}: nested more than {} levels deep (or an alias refers to its own ancestor)",
                                  position(file, node.Mark()), path.empty() ? "<document>" : path,
                                  ConfigLimits::max_depth));
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("<non-scalar key>");
      const std::string full = path.empty() ? key : path + "." + key;
      if (!it->first.IsScalar())
        throw ConfigError(fmt::format("{}: {}: keys must be plain names", position(file, it->first.Mark()), full));
      if (!seen.insert(key).second)
        throw ConfigError(fmt::format("{}: {}: duplicate key '{}'", position(file, it->first.Mark()), full, key));
      check_duplicates(it->second, file, full, depth + 1, budget);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_duplicates(node[i], file, path + "." + std::to_string(i), depth + 1, budget);
  }
}

// yaml-cpp's parser recurses once per nesting level, so deeply nested text overflows the stack
// before any node exists. This scan bounds flow nesting ([ and {) and block indentation (which
// bounds block nesting) conservatively, skipping comments and quoted scalars.
void check_text(const std::string& text, const std::string& file) {
  if (text.size() > ConfigLimits::max_bytes)
    throw ConfigError(fmt::format("{}: the document is {} bytes, more than the limit of {} bytes", file, text.size(),
                                  ConfigLimits::max_bytes));
  const int max_indent = 4 * ConfigLimits::max_depth;
  int line = 1, col = 1, flow = 0;
  char quote = 0;  // ' or " while inside a quoted scalar
  bool comment = false;
  bool line_start = true;  // still in the indentation/indicators at the start of a line
  char prev = '\n';
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const char next = i + 1 < text.size() ? text[i + 1] : '\n';
    // Quotes and brackets only open something at the start of a token; inside a plain scalar
    // ("x[1", "don't") they are text.
    const bool after_space = prev == '\n' || prev == ' ' || prev == '\t';
    const bool token_start = after_space || (flow > 0 && (prev == '[' || prev == '{' || prev == ',' || prev == ':'));
    if (c == '\n') {
      ++line;
      col = 1;
      comment = false;
      line_start = quote == 0;
      prev = c;
      continue;
    }
    if (comment) {
    } else if (quote == '"') {
      if (c == '\\') {
        ++i;  // skip the escaped character
        ++col;
      } else if (c == '"') {
        quote = 0;
      }
    } else if (quote == '\'') {
      if (c == '\'') {
        if (next == '\'') {
          ++i;
          ++col;
        } else {
          quote = 0;
        }
      }
    } else {
      if (line_start) {
        const bool indicator = (c == '-' || c == '?' || c == ':') && (next == ' ' || next == '\t' || next == '\n');
        if (c != ' ' && c != '\t' && !indicator) line_start = false;
        if (col > max_indent)
          throw ConfigError(
              fmt::format("{}:{}:{}: indented more than {} columns (nesting too deep)", file, line, col, max_indent));
      }
      if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
        comment = true;
      } else if ((c == '"' || c == '\'') && token_start) {
        quote = c;
      } else if ((c == '[' || c == '{') && (flow > 0 || after_space)) {
        if (++flow > ConfigLimits::max_depth)
          throw ConfigError(
              fmt::format("{}:{}:{}: nested more than {} levels deep", file, line, col, ConfigLimits::max_depth));
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
    }
    prev = c;
    ++col;
  }
}

// Parser events of one document: whether it has a root node (and where), or is empty.
struct DocumentProbe final : YAML::EventHandler {
  YAML::Mark start_mark = YAML::Mark::null_mark(), content_mark = YAML::Mark::null_mark();
  bool has_content = false;
  void content(const YAML::Mark& m) {
    if (!has_content) content_mark = m;
    has_content = true;
  }
  void OnDocumentStart(const YAML::Mark& m) override { start_mark = m; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { content(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { content(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content(m);
  }
  void OnMapEnd() override {}
};

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return d[b.size()];
}

// " (did you mean 'x'?)" for the closest candidate within a third of the name's length, else "".
template <class Names>
std::string closest(std::string_view name, const Names& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t dist = edit_distance(name, c);
    // Not when every character differs ('a' for 'b' is no misspelling).
    if (dist < best_d && dist < std::min(name.size(), std::string_view(c).size())) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

template <class Names>
std::string suggest(std::string_view name, const Names& candidates) {
  const std::string best = closest(name, candidates);
  return best.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", best);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

}  // namespace

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  return suggest(name, candidates);
}

std::string Range::describe() const { return fmt::format("{}{}, {}]", min_open ? "(" : "[", min, max); }

Override parse_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(fmt::format("--set {}: expected key.path=value", assignment));
  Override o;
  o.path = std::string(assignment.substr(0, eq));
  o.text = std::string(assignment.substr(eq + 1));
  for (const auto& seg : split_path(o.path))
    if (seg.empty()) throw ConfigError(fmt::format("--set {}: empty segment in key path '{}'", assignment, o.path));
  const std::string where = fmt::format("--set {}", assignment);
  try {
    check_text(o.text, where);
    o.value = YAML::Load(o.text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: cannot parse value: {}", where, e.msg));
  }
  if (!o.value.IsDefined() || o.value.IsNull()) throw ConfigError(fmt::format("{}: missing value", where));
  WalkBudget budget;
  check_duplicates(o.value, where, o.path, 0, budget);
  return o;
}

ConfigNode::ConfigNode(YAML::Node node, std::string path, std::shared_ptr<ConfigDocument> doc)
    : node_(std::move(node)),
      path_(std::move(path)),
      segments_(path_.empty() ? std::vector<std::string>{} : split_path(path_)),
      doc_(std::move(doc)),
      asked_(std::make_shared<std::set<std::string>>()) {}

std::vector<std::string> ConfigNode::segments_with(std::string_view key) const {
  auto segs = segments_;
  segs.emplace_back(key);
  return segs;
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& display_name,
                                   std::vector<Override> overrides, std::filesystem::path base_dir) {
  auto doc = std::make_shared<ConfigDocument>();
  doc->file = display_name;
  doc->base_dir = std::move(base_dir);
  doc->overrides = std::move(overrides);
  check_text(text, display_name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
    // YAML::Load silently ignores what follows the first document; a problem is one document.
    // (Not YAML::LoadAll: in yaml-cpp 0.7 it never returns on some malformed input, such as a
    // stray ',' after a top-level value, yaml-cpp issue #1040, fixed upstream by PR #1319. The
    // parser is asked for at most one more document instead.)
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentProbe first, second;
    parser.HandleNextDocument(first);
    if (parser.HandleNextDocument(second)) {
      if (second.has_content)
        throw ConfigError(fmt::format("{}: a problem file holds one YAML document; a second one starts here",
                                      position(display_name, second.content_mark)));
      throw ConfigError(fmt::format("{}: YAML syntax error: unexpected text after the end of the document",
                                    position(display_name, second.start_mark)));
    }
  } catch (const YAML::ParserException& e) {
    throw ConfigError(fmt::format("{}: YAML syntax error: {}", position(display_name, e.mark), e.msg));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: YAML error: {}", position(display_name, e.mark), e.msg));
  }
  if (!root.IsMap())
    throw ConfigError(fmt::format("{}: the document must be a map of keys, got {}", position(display_name, root.Mark()),
                                  scalar_text(root)));
  WalkBudget budget;
  check_duplicates(root, display_name, "", 0, budget);
  return ConfigNode(root, "", doc);
}

ConfigNode ConfigNode::load_file(const std::filesystem::path& file, std::vector<Override> overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw ConfigError(fmt::format("{}: no such file", file.string()));
  if (!std::filesystem::is_regular_file(file, ec))
    throw ConfigError(fmt::format("{}: not a regular file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  auto base = file.parent_path();
  return load_string(ss.str(), file.string(), std::move(overrides), base.empty() ? std::filesystem::path(".") : base);
}

std::string ConfigNode::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ConfigNode::is_map() const { return node_.IsMap(); }
bool ConfigNode::is_sequence() const { return node_.IsSequence(); }
bool ConfigNode::is_defined() const { return node_.IsDefined() && !node_.IsNull(); }

std::string ConfigNode::position_of(const YAML::Node& n, const Override* o) const {
  if (o) return fmt::format("--set {}={}", o->path, o->text);
  const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
  return position(doc_->file, m.is_null() ? anchor_ : m);
}

void ConfigDocument::check_writable(std::string_view what) const {
  if (frozen)
    throw Error(
        fmt::format("{}: internal error: {} after the configuration was frozen (a loaded problem is "
                    "read-only; build from ConfigNode::detached())",
                    file, what));
}

ConfigNode ConfigNode::detached() const {
  auto copy = std::make_shared<ConfigDocument>();
  copy->file = doc_->file;
  copy->base_dir = doc_->base_dir;
  copy->overrides = doc_->overrides;
  for (auto& o : copy->overrides) o.used = false;
  copy->list_paths = doc_->list_paths;
  ConfigNode c(node_, path_, std::move(copy));
  c.segments_ = segments_;
  c.anchor_ = anchor_;
  c.origin_ = nullptr;
  if (origin_)  // point at the copy's override, not the shared document's
    for (const auto& o : c.doc_->overrides)
      if (o.path == origin_->path) c.origin_ = &o;
  return c;
}

ConfigNode::Lookup ConfigNode::lookup(std::string_view key) const {
  if (doc_->frozen) doc_->check_writable(fmt::format("reading '{}'", key_path(key)));
  asked_->insert(std::string(key));
  Lookup l;
  const std::string full = key_path(key);
  for (auto& o : doc_->overrides) {
    if (o.path == full) {
      o.used = true;
      l.node = o.value;
      l.override_ = &o;
      l.found = true;
      return l;
    }
  }
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key) {
        l.node = it->second;
        l.override_ = origin_;
        l.found = true;
        // A key written without a value is not "use the default": say so (at the key: an empty
        // value's own position is wherever the next token starts).
        if (it->second.IsNull())
          fail_at(Lookup{it->first, origin_, true}, key,
                  "has no value (give one, or leave the key out to use the default)");
        return l;
      }
    }
  }
  return l;
}

std::optional<std::string> ConfigNode::peek(std::string_view key) const {
  const std::string full = key_path(key);
  for (const auto& o : doc_->overrides)
    if (o.path == full) return o.value.IsScalar() ? std::optional<std::string>(o.value.Scalar()) : std::nullopt;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.Scalar() == key)
        return it->second.IsScalar() ? std::optional<std::string>(it->second.Scalar()) : std::nullopt;
  return std::nullopt;
}

std::string ConfigNode::where(std::string_view key) const {
  if (!key.empty()) {
    const std::string full = key_path(key);
    for (const auto& o : doc_->overrides)
      if (o.path == full) return fmt::format("--set {}={}", o.path, o.text);
    if (node_.IsMap())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.Scalar() == key) return position_of(it->second, origin_);
  }
  return position_of(node_, origin_);
}

void ConfigNode::missing(std::string_view key, const char* what) const {
  if (node_.IsMap()) {
    std::vector<std::string> unasked;
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (!asked_->count(it->first.Scalar())) unasked.push_back(it->first.Scalar());
    const std::string near = closest(key, unasked);
    if (!near.empty())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.Scalar() == near)
          throw ConfigError(fmt::format("{}: {}: missing {} '{}' (is '{}' a misspelling of it?)",
                                        position_of(it->first, origin_), key_path(key), what, key, near));
  }
  fail(key, fmt::format("missing {} '{}'", what, key));
}

void ConfigNode::fail(std::string_view key, const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

void ConfigNode::fail(const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}: {}", where(), path_.empty() ? "<document>" : path_, message));
}

void ConfigNode::fail_at(const Lookup& l, std::string_view key, const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}: {}", position_of(l.node, l.override_), key_path(key), message));
}

void ConfigNode::mark_used(std::string_view key) const {
  if (doc_->frozen) doc_->check_writable(fmt::format("recording '{}'", key_path(key)));
  doc_->consumed.insert(key_path(key));
}

void ConfigNode::record(std::string_view key, const YAML::Node& value) const {
  mark_used(key);
  // By segment, not by splitting the dotted path: a map keyed by paths (`solver.tune`,
  // `plant_variation`) keeps `tiles.0.tilings` as one key, so the resolved file reads back.
  const auto segs = segments_with(key);
  YAML::Node cur = doc_->resolved;
  std::string prefix;
  bool in_list = false;  // cur is the sequence of a list read by list()
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const auto& s = segs[i];
    prefix = i == 0 ? s : prefix + "." + s;
    const bool is_list = doc_->list_paths.count(prefix) > 0;
    YAML::Node next;
    if (in_list && is_index(s)) {
      const std::size_t idx = std::stoul(s);
      while (cur.size() <= idx) cur.push_back(YAML::Node(YAML::NodeType::Map));
      next = cur[idx];
    } else {
      if (!cur[s].IsDefined() || cur[s].IsNull())
        cur[s] = YAML::Node(is_list ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      next = cur[s];
    }
    cur.reset(next);
    in_list = is_list;
  }
  // Numbers as their shortest round-trip text (0.07, not 0.070000000000000007); lists of scalars in
  // flow style, so the resolved file reads like the input and reloading it is a fixed point.
  YAML::Node v = YAML::Clone(value);
  if (v.IsSequence()) {
    bool scalars = true;
    for (std::size_t i = 0; i < v.size(); ++i) scalars = scalars && v[i].IsScalar();
    if (scalars) v.SetStyle(YAML::EmitterStyle::Flow);
  }
  cur[segs.back()] = v;
}

namespace {
YAML::Node number_node(double v) { return YAML::Node(fmt::format("{}", v)); }
}  // namespace

bool ConfigNode::has(std::string_view key) const {
  const std::string full = key_path(key);
  for (const auto& o : doc_->overrides)
    if (o.path == full) return true;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.Scalar() == key) return true;  // present; a missing value is reported when read
  return false;
}

double ConfigNode::to_number(const Lookup& l, std::string_view key, Range range) const {
  if (!l.node.IsScalar()) fail_at(l, key, fmt::format("expected a number, got {}", scalar_text(l.node)));
  double v = 0.0;
  const std::string& s = l.node.Scalar();
  try {
    v = l.node.as<double>();
  } catch (const YAML::Exception&) {
    fail_at(l, key, fmt::format("expected a number, got '{}'", s));
  }
  if (!std::isfinite(v)) fail_at(l, key, fmt::format("non-finite number '{}' is not allowed", s));
  if (!range.contains(v)) fail_at(l, key, fmt::format("{} is out of range {}", s, range.describe()));
  return v;
}

double ConfigNode::number(std::string_view key, Range range) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  const double v = to_number(l, key, range);
  record(key, number_node(v));
  return v;
}

double ConfigNode::number(std::string_view key, double fallback, Range range) const {
  auto l = lookup(key);
  if (!l.found) {
    record(key, number_node(fallback));
    return fallback;
  }
  const double v = to_number(l, key, range);
  record(key, number_node(v));
  return v;
}

std::int64_t ConfigNode::integer(std::string_view key, Range range) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  const double v = to_number(l, key, range);
  if (v != std::floor(v) || std::fabs(v) > 9.0e15)
    fail_at(l, key, fmt::format("expected an integer, got {}", l.node.Scalar()));
  const auto i = static_cast<std::int64_t>(v);
  record(key, YAML::Node(i));
  return i;
}

std::int64_t ConfigNode::integer(std::string_view key, std::int64_t fallback, Range range) const {
  if (!has(key)) {
    lookup(key);
    record(key, YAML::Node(fallback));
    return fallback;
  }
  return integer(key, range);
}

std::string ConfigNode::string(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  if (!l.node.IsScalar()) fail_at(l, key, fmt::format("expected a string, got {}", scalar_text(l.node)));
  record(key, l.node);
  return l.node.Scalar();
}

std::string ConfigNode::string(std::string_view key, const std::string& fallback) const {
  if (!has(key)) {
    lookup(key);
    record(key, YAML::Node(fallback));
    return fallback;
  }
  return string(key);
}

std::string ConfigNode::choice(std::string_view key, const std::vector<std::string>& choices,
                               std::optional<std::string> fallback) const {
  std::string v;
  if (fallback && !has(key)) {
    v = *fallback;
    lookup(key);
    record(key, YAML::Node(v));
    return v;
  }
  v = string(key);
  for (const auto& c : choices)
    if (c == v) return v;
  auto l = lookup(key);
  fail_at(l, key, fmt::format("'{}' is not one of: {}{}", v, fmt::join(choices, ", "), suggest(v, choices)));
}

bool ConfigNode::boolean(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  bool b = false;
  if (!l.node.IsScalar()) fail_at(l, key, fmt::format("expected true or false, got {}", scalar_text(l.node)));
  try {
    b = l.node.as<bool>();
  } catch (const YAML::Exception&) {
    fail_at(l, key, fmt::format("expected true or false, got '{}'", l.node.Scalar()));
  }
  record(key, YAML::Node(b));
  return b;
}

bool ConfigNode::boolean(std::string_view key, bool fallback) const {
  if (!has(key)) {
    lookup(key);
    record(key, YAML::Node(fallback));
    return fallback;
  }
  return boolean(key);
}

std::vector<double> ConfigNode::numbers(std::string_view key, Range range) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list of numbers, got {}", scalar_text(l.node)));
  std::vector<double> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    Lookup e{std::as_const(l.node)[i], l.override_, true};  // const access: never writes the shared tree
    out.push_back(to_number(e, fmt::format("{}.{}", key, i), range));
  }
  record(key, l.node);
  return out;
}

std::vector<std::string> ConfigNode::strings(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "key");
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list of names, got {}", scalar_text(l.node)));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    const YAML::Node item = std::as_const(l.node)[i];  // const access: never writes the shared tree
    if (!item.IsScalar())
      fail_at(Lookup{item, l.override_, true}, fmt::format("{}.{}", key, i),
              fmt::format("expected a name, got {}", scalar_text(item)));
    out.push_back(item.Scalar());
  }
  record(key, l.node);
  return out;
}

std::vector<std::string> ConfigNode::strings(std::string_view key, const std::vector<std::string>& fallback) const {
  if (!has(key)) {
    lookup(key);
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& s : fallback) n.push_back(s);
    record(key, n);
    return fallback;
  }
  return strings(key);
}

std::filesystem::path ConfigNode::file(std::string_view key) const {
  auto l = lookup(key);
  const std::string name = string(key);
  if (name.empty()) fail_at(l, key, "expected a file name, got an empty string");
  std::filesystem::path p(name);
  doc_->file_keys.push_back(segments_with(key));
  if (p.is_relative()) p = doc_->base_dir / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) fail_at(l, key, fmt::format("file '{}' not found", p.string()));
  return p;
}

bool ConfigNode::is_map_at(std::string_view key) const {
  const auto l = lookup(key);
  return l.found && l.node.IsMap();
}

ConfigNode ConfigNode::child(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "section");
  if (!l.node.IsMap()) fail_at(l, key, fmt::format("expected a map of keys, got {}", scalar_text(l.node)));
  mark_used(key);
  ConfigNode c(l.node, key_path(key), doc_);
  c.segments_ = segments_with(key);
  c.origin_ = l.override_;
  c.anchor_ = l.node.Mark();
  return c;
}

ConfigNode ConfigNode::optional_child(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) {
    // Absent: an empty view, so defaults apply and are recorded; errors point at the parent.
    ConfigNode c(YAML::Node(YAML::NodeType::Map), key_path(key), doc_);
    c.segments_ = segments_with(key);
    c.origin_ = origin_;
    const YAML::Mark m = node_.Mark();
    c.anchor_ = m.is_null() ? anchor_ : m;
    return c;
  }
  return child(key);
}

std::vector<ConfigNode> ConfigNode::list(std::string_view key, bool allow_empty) const {
  auto l = lookup(key);
  if (!l.found) missing(key, "list");
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list, got {}", scalar_text(l.node)));
  if (!allow_empty && l.node.size() == 0) fail_at(l, key, "the list must not be empty");
  mark_used(key);
  doc_->list_paths.insert(key_path(key));
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    const std::string element = fmt::format("{}.{}", key, i);
    const YAML::Node item = std::as_const(l.node)[i];  // const access: never writes the shared tree
    if (!item.IsMap())
      fail_at(Lookup{item, l.override_, true}, element,
              fmt::format("expected a map of keys, got {}", scalar_text(item)));
    ConfigNode c(item, key_path(element), doc_);
    c.segments_ = segments_with(key);
    c.segments_.push_back(std::to_string(i));
    c.origin_ = l.override_;
    c.anchor_ = item.Mark();
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

double ConfigNode::as_number(Range range) const {
  Lookup l{node_, origin_, true};
  return to_number(l, "", range);
}

void ConfigNode::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string& k = it->first.Scalar();
    if (asked_->count(k)) continue;
    std::string known;
    for (const auto& a : *asked_) known += (known.empty() ? "" : ", ") + a;
    throw ConfigError(fmt::format("{}: {}: unknown key '{}'{}{}", position_of(it->first, origin_), key_path(k), k,
                                  suggest(k, *asked_),
                                  known.empty() ? std::string() : " (known keys here: " + known + ")"));
  }
}

void ConfigNode::check_overrides_used(const ConfigDocument& doc) {
  for (const auto& o : doc.overrides)
    if (!o.used)
      throw ConfigError(fmt::format("--set {}={}: no such key '{}' in {}{}", o.path, o.text, o.path, doc.file,
                                    suggest(o.path, doc.consumed)));
}

std::string resolved_yaml(const ConfigDocument& doc) {
  YAML::Emitter out;
  out << doc.resolved;
  return std::string(out.c_str()) + "\n";
}

}  // namespace mdp
