#include "mdp/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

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

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// yaml-cpp silently keeps duplicate keys; reject them, anywhere in the document.
void check_duplicates(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("<non-scalar key>");
      const std::string full = path.empty() ? key : path + "." + key;
      if (!it->first.IsScalar())
        throw ConfigError(fmt::format("{}: {}: keys must be plain names", position(file, it->first.Mark()), full));
      if (!seen.insert(key).second)
        throw ConfigError(fmt::format("{}: {}: duplicate key '{}'", position(file, it->first.Mark()), full, key));
      check_duplicates(it->second, file, full);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_duplicates(node[i], file, path + "." + std::to_string(i));
  }
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

}  // namespace

std::string Range::describe() const {
  return fmt::format("{}{}, {}]", min_open ? "(" : "[", min, max);
}

Override parse_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(fmt::format("--set {}: expected key.path=value", assignment));
  Override o;
  o.path = std::string(assignment.substr(0, eq));
  o.text = std::string(assignment.substr(eq + 1));
  for (const auto& seg : split_path(o.path))
    if (seg.empty()) throw ConfigError(fmt::format("--set {}: empty segment in key path '{}'", assignment, o.path));
  try {
    o.value = YAML::Load(o.text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("--set {}: cannot parse value: {}", assignment, e.msg));
  }
  if (!o.value.IsDefined() || o.value.IsNull())
    throw ConfigError(fmt::format("--set {}: missing value", assignment));
  return o;
}

ConfigNode::ConfigNode(YAML::Node node, std::string path, std::shared_ptr<ConfigDocument> doc)
    : node_(std::move(node)), path_(std::move(path)), doc_(std::move(doc)),
      asked_(std::make_shared<std::set<std::string>>()) {}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& display_name,
                                   std::vector<Override> overrides, std::filesystem::path base_dir) {
  auto doc = std::make_shared<ConfigDocument>();
  doc->file = display_name;
  doc->base_dir = std::move(base_dir);
  doc->overrides = std::move(overrides);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(fmt::format("{}: YAML syntax error: {}", position(display_name, e.mark), e.msg));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: YAML error: {}", position(display_name, e.mark), e.msg));
  }
  if (!root.IsMap())
    throw ConfigError(fmt::format("{}: the document must be a map of keys, got {}", position(display_name, root.Mark()),
                                  scalar_text(root)));
  check_duplicates(root, display_name, "");
  return ConfigNode(root, "", doc);
}

ConfigNode ConfigNode::load_file(const std::filesystem::path& file, std::vector<Override> overrides) {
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

ConfigNode::Lookup ConfigNode::lookup(std::string_view key) const {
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
        l.found = !it->second.IsNull();
        return l;
      }
    }
  }
  return l;
}

std::string ConfigNode::where(std::string_view key) const {
  if (!key.empty()) {
    const std::string full = key_path(key);
    for (const auto& o : doc_->overrides)
      if (o.path == full) return fmt::format("--set {}={}", o.path, o.text);
    if (node_.IsMap())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.Scalar() == key) return position(doc_->file, it->second.Mark());
  }
  return position(doc_->file, node_.Mark());
}

void ConfigNode::fail(std::string_view key, const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

void ConfigNode::fail(const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}: {}", where(), path_.empty() ? "<document>" : path_, message));
}

void ConfigNode::fail_at(const Lookup& l, std::string_view key, const std::string& message) const {
  if (l.override_)
    throw ConfigError(fmt::format("--set {}={}: {}: {}", l.override_->path, l.override_->text, key_path(key), message));
  throw ConfigError(fmt::format("{}: {}: {}", position(doc_->file, l.node.Mark()), key_path(key), message));
}

void ConfigNode::mark_used(std::string_view key) const { doc_->consumed.insert(key_path(key)); }

void ConfigNode::record(std::string_view key, const YAML::Node& value) const {
  mark_used(key);
  auto segs = split_path(key_path(key));
  YAML::Node cur = doc_->resolved;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const auto& s = segs[i];
    YAML::Node next;
    if (is_index(s) && (cur.IsSequence() || cur.IsNull() || !cur.IsDefined())) {
      const std::size_t idx = std::stoul(s);
      while (cur.size() <= idx && (cur.IsSequence() || cur.IsNull() || !cur.IsDefined()))
        cur.push_back(YAML::Node(YAML::NodeType::Map));
      next = cur[idx];
    } else {
      if (!cur[s].IsDefined() || cur[s].IsNull()) cur[s] = YAML::Node(YAML::NodeType::Map);
      next = cur[s];
    }
    cur.reset(next);
  }
  cur[segs.back()] = YAML::Clone(value);
}

bool ConfigNode::has(std::string_view key) const {
  const std::string full = key_path(key);
  for (const auto& o : doc_->overrides)
    if (o.path == full) return true;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.Scalar() == key) return !it->second.IsNull();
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
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
  const double v = to_number(l, key, range);
  record(key, YAML::Node(v));
  return v;
}

double ConfigNode::number(std::string_view key, double fallback, Range range) const {
  auto l = lookup(key);
  if (!l.found) {
    record(key, YAML::Node(fallback));
    return fallback;
  }
  const double v = to_number(l, key, range);
  record(key, YAML::Node(v));
  return v;
}

std::int64_t ConfigNode::integer(std::string_view key, Range range) const {
  auto l = lookup(key);
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
  const double v = to_number(l, key, range);
  if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail_at(l, key, fmt::format("expected an integer, got {}", l.node.Scalar()));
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
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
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
  fail_at(l, key, fmt::format("'{}' is not one of: {}", v, fmt::join(choices, ", ")));
}

bool ConfigNode::boolean(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
  bool b = false;
  if (!l.node.IsScalar()) fail_at(l, key, "expected true or false");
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
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list of numbers, got {}", scalar_text(l.node)));
  std::vector<double> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    Lookup e{l.node[i], l.override_, true};
    out.push_back(to_number(e, key, range));
  }
  record(key, l.node);
  return out;
}

std::vector<std::string> ConfigNode::strings(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) fail(key, fmt::format("missing key '{}'", key));
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list of names, got {}", scalar_text(l.node)));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    if (!l.node[i].IsScalar()) fail_at(Lookup{l.node[i], l.override_, true}, key, "expected a name");
    out.push_back(l.node[i].Scalar());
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
  std::filesystem::path p(name);
  if (p.is_relative()) p = doc_->base_dir / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) fail_at(l, key, fmt::format("file '{}' not found", p.string()));
  return p;
}

ConfigNode ConfigNode::child(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) fail(key, fmt::format("missing section '{}'", key));
  if (!l.node.IsMap()) fail_at(l, key, fmt::format("expected a map of keys, got {}", scalar_text(l.node)));
  mark_used(key);
  return ConfigNode(l.node, key_path(key), doc_);
}

ConfigNode ConfigNode::optional_child(std::string_view key) const {
  auto l = lookup(key);
  if (!l.found) return ConfigNode(YAML::Node(YAML::NodeType::Map), key_path(key), doc_);
  if (!l.node.IsMap()) fail_at(l, key, fmt::format("expected a map of keys, got {}", scalar_text(l.node)));
  mark_used(key);
  return ConfigNode(l.node, key_path(key), doc_);
}

std::vector<ConfigNode> ConfigNode::list(std::string_view key, bool allow_empty) const {
  auto l = lookup(key);
  if (!l.found) fail(key, fmt::format("missing list '{}'", key));
  if (!l.node.IsSequence()) fail_at(l, key, fmt::format("expected a list, got {}", scalar_text(l.node)));
  if (!allow_empty && l.node.size() == 0) fail_at(l, key, "the list must not be empty");
  mark_used(key);
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < l.node.size(); ++i) {
    out.emplace_back(l.node[i], key_path(key) + "." + std::to_string(i), doc_);
    if (!l.node[i].IsMap())
      throw ConfigError(fmt::format("{}: {}.{}: expected a map of keys, got {}", position(doc_->file, l.node[i].Mark()),
                                    key_path(key), i, scalar_text(l.node[i])));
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
  Lookup l{node_, nullptr, true};
  return to_number(l, "", range);
}

void ConfigNode::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string& k = it->first.Scalar();
    if (asked_->count(k)) continue;
    std::string known;
    for (const auto& a : *asked_) known += (known.empty() ? "" : ", ") + a;
    throw ConfigError(fmt::format("{}: {}: unknown key '{}'{}", position(doc_->file, it->first.Mark()), key_path(k), k,
                                  known.empty() ? std::string() : " (known keys here: " + known + ")"));
  }
}

void ConfigNode::check_overrides_used(const ConfigDocument& doc) {
  for (const auto& o : doc.overrides)
    if (!o.used) throw ConfigError(fmt::format("--set {}={}: no such key '{}' in {}", o.path, o.text, o.path, doc.file));
}

std::string resolved_yaml(const ConfigDocument& doc) {
  YAML::Emitter out;
  out << doc.resolved;
  return std::string(out.c_str()) + "\n";
}

}  // namespace mdp
