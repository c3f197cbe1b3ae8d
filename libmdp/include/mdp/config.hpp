#pragma once
// Strict YAML configuration: every key a plugin reads is recorded, unknown, duplicate, missing,
// mistyped, non-finite and out-of-range values are errors "FILE:LINE:COL: key.path: message",
// `--set key.path=value` overrides apply to any key, and every value used (defaults included)
// is recorded into a resolved tree that runs write beside their results.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mdp/error.hpp"

namespace mdp {

/// Inclusive numeric bounds for a configuration value.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: value must be > min
  static Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range unit() { return {0.0, 1.0, false}; }
  bool contains(double v) const { return (min_open ? v > min : v >= min) && v <= max; }
  std::string describe() const;
};

/// One `--set path=value` override.
struct Override {
  std::string path;
  std::string text;  ///< the value as typed
  YAML::Node value;
  bool used = false;
};

/// State shared by all nodes of one loaded document. Reading a key records into it (what was
/// asked, the resolved tree, which overrides were used); once `frozen`, any such write throws
/// mdp::Error, so a document shared between threads (a loaded Problem's) is never written. Later
/// builds read through ConfigNode::detached(), which records into a private copy.
struct ConfigDocument {
  std::string file;                ///< as shown in messages
  std::filesystem::path base_dir;  ///< relative file names resolve against this
  std::vector<Override> overrides;
  YAML::Node resolved = YAML::Node(YAML::NodeType::Map);  ///< every value used
  std::set<std::string> consumed;                         ///< full paths read
  std::set<std::string> list_paths;                       ///< paths read as lists (their elements resolve as sequences)
  /// Where values read as file names sit in `resolved` (by segment), so a copy of the file written
  /// elsewhere can make them absolute (`mdp fit`'s fitted problem).
  std::vector<std::vector<std::string>> file_keys;
  bool frozen = false;  ///< no more recording: writes throw
  /// Throws mdp::Error naming `what` when frozen.
  void check_writable(std::string_view what) const;
};

/// Limits on a problem document, checked before and while parsing so that hostile or broken input
/// is an error and never a stack overflow or a hang (yaml-cpp's parser recurses per nesting level).
struct ConfigLimits {
  static constexpr std::size_t max_bytes = 8u << 20;  ///< document size
  static constexpr int max_depth = 64;                ///< nesting of maps and lists
  static constexpr std::size_t max_nodes = 1000000;   ///< nodes visited (aliases count each time)
};

/// Parses "a.b.c=value" (value parsed as YAML so lists work) into an Override.
Override parse_override(std::string_view assignment);

/// A view of one YAML node with strict accessors. Cheap to copy.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path, std::shared_ptr<ConfigDocument> doc);

  /// Loads and parses a file; throws ConfigError with position on syntax errors and duplicate keys.
  static ConfigNode load_file(const std::filesystem::path& file, std::vector<Override> overrides = {});
  /// Parses text (for tests and for plugin parameter files).
  static ConfigNode load_string(const std::string& text, const std::string& display_name,
                                std::vector<Override> overrides = {}, std::filesystem::path base_dir = {});

  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const;
  const ConfigDocument& document() const { return *doc_; }
  /// The same node over a private copy of its document (file, overrides, lists read): reading it
  /// records there and never into this one, so a frozen, shared document can build again, from
  /// any thread. The YAML tree itself is shared and only read.
  ConfigNode detached() const;
  std::shared_ptr<ConfigDocument> shared_document() const { return doc_; }
  bool is_map() const;
  bool is_sequence() const;
  bool is_defined() const;

  bool has(std::string_view key) const;
  /// Whether a present key's value (overrides applied) is a map: for keys that take several forms.
  bool is_map_at(std::string_view key) const;
  /// The scalar text of a present key (overrides applied) without recording it: for choosing
  /// between sections before one is read. Empty when absent or not a scalar.
  std::optional<std::string> peek(std::string_view key) const;
  double number(std::string_view key, Range range = {}) const;
  double number(std::string_view key, double fallback, Range range = {}) const;
  std::int64_t integer(std::string_view key, Range range = {}) const;
  std::int64_t integer(std::string_view key, std::int64_t fallback, Range range = {}) const;
  std::string string(std::string_view key) const;
  std::string string(std::string_view key, const std::string& fallback) const;
  /// One of `choices`; the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt) const;
  bool boolean(std::string_view key) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::vector<double> numbers(std::string_view key, Range range = {}) const;
  std::vector<std::string> strings(std::string_view key) const;
  std::vector<std::string> strings(std::string_view key, const std::vector<std::string>& fallback) const;
  /// A file name resolved relative to the document; must exist.
  std::filesystem::path file(std::string_view key) const;

  /// A required map child.
  ConfigNode child(std::string_view key) const;
  /// An optional map child (an empty map view when absent, so defaults apply and are recorded).
  ConfigNode optional_child(std::string_view key) const;
  /// A required sequence of nodes.
  std::vector<ConfigNode> list(std::string_view key, bool allow_empty = false) const;
  /// The keys of a map node, in file order (for sections keyed by user-chosen names).
  std::vector<std::string> keys() const;
  /// The node as a scalar/sequence value (this node itself), for list elements.
  double as_number(Range range = {}) const;

  /// Reports every key present in this map that no accessor asked for.
  void finish() const;
  /// Reports `--set` overrides that named no key that was read.
  static void check_overrides_used(const ConfigDocument& doc);

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail(const std::string& message) const;
  /// "FILE:LINE:COL" for this node (or the key's value when given and present).
  std::string where(std::string_view key = {}) const;

 private:
  struct Lookup {
    YAML::Node node;
    const Override* override_ = nullptr;
    bool found = false;
  };
  Lookup lookup(std::string_view key) const;
  /// A required `key` is absent: the error points at a present key that looks like a misspelling of it.
  [[noreturn]] void missing(std::string_view key, const char* what) const;
  [[noreturn]] void fail_at(const Lookup& l, std::string_view key, const std::string& message) const;
  double to_number(const Lookup& l, std::string_view key, Range range) const;
  void record(std::string_view key, const YAML::Node& value) const;
  void mark_used(std::string_view key) const;

  /// "FILE:LINE:COL" of a node of this view (or "--set path=value" when it came from an override).
  std::string position_of(const YAML::Node& n, const Override* o) const;

  std::vector<std::string> segments_with(std::string_view key) const;

  YAML::Node node_;
  std::string path_;
  std::vector<std::string> segments_;  ///< path_'s keys (a key may itself contain dots)
  std::shared_ptr<ConfigDocument> doc_;
  std::shared_ptr<std::set<std::string>> asked_;  ///< keys asked of this map (for finish())
  YAML::Mark anchor_ = YAML::Mark::null_mark();   ///< where an absent optional section would be
  const Override* origin_ = nullptr;              ///< the override this node's value came from
};

/// " (did you mean 'x'?)" naming the candidate closest to `name` (edit distance within a third of
/// its length), or "" when none is close: for messages about unknown names.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

/// Writes the resolved tree of a document as YAML text.
std::string resolved_yaml(const ConfigDocument& doc);

}  // namespace mdp
