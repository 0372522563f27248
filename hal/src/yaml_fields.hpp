#pragma once
// Private helpers of the YAML loaders: typed, range-checked reads of scalar
// fields and maps that reject unknown and duplicate keys, all failing with a
// ConfigError that names file:line and the dotted field path.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace skillsynth::hal::detail {

/// One value of the document and its dotted path (`actuators[3].encoder.sign`).
/// `line` is where to point for the value as a whole: the key's line for a map
/// entry (a null or block value's own mark is on a later line), 0 to use the
/// node's mark (list items).
struct Field {
  YAML::Node node;
  std::string path;
  int line = 0;
};

/// The file being read; every check fails through it.
class YamlContext {
 public:
  explicit YamlContext(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// 1-based line of `node`, 0 if yaml-cpp has no mark for it.
  [[nodiscard]] static int lineOf(const YAML::Node& node);

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& problem) const;
  [[noreturn]] void fail(int line, const std::string& field, const std::string& problem) const;
  [[noreturn]] void fail(const Field& field, const std::string& problem) const {
    fail(field.line > 0 ? field.line : lineOf(field.node), field.path, problem);
  }

  /// A plain (unquoted) scalar that parses completely as a finite double.
  [[nodiscard]] double number(const Field& field) const;
  [[nodiscard]] double positive(const Field& field) const;     ///< number > 0
  [[nodiscard]] double nonNegative(const Field& field) const;  ///< number >= 0
  [[nodiscard]] double nonZero(const Field& field) const;      ///< number != 0
  /// number in (0, max]: times (converted to ns) and gains must stay bounded.
  [[nodiscard]] double positiveAtMost(const Field& field, double max) const;
  /// number in [0, max].
  [[nodiscard]] double nonNegativeAtMost(const Field& field, double max) const;
  /// A plain decimal integer in [lo, hi].
  [[nodiscard]] std::int64_t integer(const Field& field, std::int64_t lo, std::int64_t hi) const;
  /// A name usable as a CSV column and DDS field: [A-Za-z_][A-Za-z0-9_]*, at most 63 characters.
  [[nodiscard]] std::string identifier(const Field& field) const;
  /// A sequence node (possibly empty).
  void requireSequence(const Field& field) const;

 private:
  std::string file_;
};

/// A YAML map whose keys have been checked against an allowed list (unknown
/// keys and duplicates are errors: a typo must not fall back to a default).
// NOLINTNEXTLINE(bugprone-exception-escape): yaml-cpp Node assignment is not noexcept
class MapView {
 public:
  /// Fails unless `field.node` is a map with only `allowed` keys, each once.
  MapView(const YamlContext& ctx, const Field& field, const std::vector<std::string_view>& allowed);

  /// The value of `key`, if present.
  [[nodiscard]] std::optional<Field> find(std::string_view key) const;
  /// The value of `key`; fails with "missing" at this map's line if absent.
  [[nodiscard]] Field require(std::string_view key) const;

  [[nodiscard]] const YAML::Node& node() const noexcept { return node_; }
  /// Line of the map as a whole (its key's line when it is a map entry).
  [[nodiscard]] int line() const noexcept { return line_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// Dotted path of a child key.
  [[nodiscard]] std::string childPath(std::string_view key) const;

 private:
  const YamlContext* ctx_;
  YAML::Node node_;
  std::string path_;
  int line_;
  struct Entry {
    std::string key;
    YAML::Node value;
    int key_line;
  };
  std::vector<Entry> entries_;
};

/// The whole of a config file. Fails with a ConfigError naming the file when
/// it is missing, not a regular file, or cannot be opened or read.
[[nodiscard]] std::string readConfigFile(const std::filesystem::path& path);

/// The YAML document in `text`; a syntax error fails at its line of `name`.
[[nodiscard]] YAML::Node parseDocument(std::string_view text, const std::string& name);

/// Dotted path `parent.key` (just `key` at the top level).
[[nodiscard]] std::string joinPath(const std::string& parent, std::string_view key);

}  // namespace skillsynth::hal::detail
