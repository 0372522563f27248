#include "yaml_fields.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "skillsynth/hal/config_error.hpp"

namespace skillsynth::hal::detail {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return '\'' + node.Scalar() + '\'';
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// yaml-cpp tags quoted scalars "!" and plain ones "?": a quoted "5" is a
// string in YAML, and accepting it as a number would hide a mistake.
bool isQuoted(const YAML::Node& node) {
  return node.Tag() == "!";
}

bool isYamlNonFinite(std::string_view s) {
  static constexpr std::string_view kSpellings[] = {".inf",  ".Inf",  ".INF",  "+.inf",
                                                    "+.Inf", "+.INF", "-.inf", "-.Inf",
                                                    "-.INF", ".nan",  ".NaN",  ".NAN"};
  return std::find(std::begin(kSpellings), std::end(kSpellings), s) != std::end(kSpellings);
}

std::string formatNumber(double value) {
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return {buf.data(), result.ptr};
}

}  // namespace

std::string joinPath(const std::string& parent, std::string_view key) {
  if (parent.empty()) {
    return std::string(key);
  }
  return parent + '.' + std::string(key);
}

int YamlContext::lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) {
    return 0;
  }
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlContext::fail(const YAML::Node& at, const std::string& field,
                       const std::string& problem) const {
  fail(lineOf(at), field, problem);
}

void YamlContext::fail(int line, const std::string& field, const std::string& problem) const {
  throw ConfigError(file_, line, field, problem);
}

double YamlContext::number(const Field& field) const {
  const YAML::Node& n = field.node;
  if (!n.IsScalar()) {
    fail(field, "expected a number, got " + describe(n));
  }
  if (isQuoted(n)) {
    fail(field, "expected a number, got the quoted string " + describe(n));
  }
  std::string_view s = n.Scalar();
  if (isYamlNonFinite(s)) {
    fail(field, "must be a finite number, got " + describe(n));
  }
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);  // from_chars takes no '+'
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail(field, "must be a finite number, got " + describe(n));
  }
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty()) {
    fail(field, "expected a number, got " + describe(n));
  }
  if (!std::isfinite(value)) {
    fail(field, "must be a finite number, got " + describe(n));
  }
  return value;
}

double YamlContext::positive(const Field& field) const {
  const double v = number(field);
  if (!(v > 0.0)) {
    fail(field, "must be > 0, got " + formatNumber(v));
  }
  return v;
}

double YamlContext::nonNegative(const Field& field) const {
  const double v = number(field);
  if (v < 0.0) {
    fail(field, "must be >= 0, got " + formatNumber(v));
  }
  return v;
}

double YamlContext::positiveAtMost(const Field& field, double max) const {
  const double v = positive(field);
  if (!(v <= max)) {
    fail(field, "must be <= " + formatNumber(max) + ", got " + formatNumber(v));
  }
  return v;
}

double YamlContext::nonNegativeAtMost(const Field& field, double max) const {
  const double v = nonNegative(field);
  if (!(v <= max)) {
    fail(field, "must be <= " + formatNumber(max) + ", got " + formatNumber(v));
  }
  return v;
}

double YamlContext::nonZero(const Field& field) const {
  const double v = number(field);
  if (v == 0.0) {
    fail(field, "must not be 0");
  }
  return v;
}

std::int64_t YamlContext::integer(const Field& field, std::int64_t lo, std::int64_t hi) const {
  const YAML::Node& n = field.node;
  if (!n.IsScalar() || isQuoted(n)) {
    fail(field, "expected an integer, got " + describe(n));
  }
  std::string_view s = n.Scalar();
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
  }
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) {
    fail(field,
         "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + describe(n));
  }
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty()) {
    fail(field, "expected an integer, got " + describe(n));
  }
  if (value < lo || value > hi) {
    fail(field, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(value));
  }
  return value;
}

std::string YamlContext::identifier(const Field& field) const {
  const YAML::Node& n = field.node;
  if (!n.IsScalar()) {
    fail(field, "expected a name, got " + describe(n));
  }
  const std::string& s = n.Scalar();
  constexpr std::size_t kMaxLength = 63;
  const auto is_start = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto is_rest = [&](char c) { return is_start(c) || (c >= '0' && c <= '9'); };
  if (s.empty() || !is_start(s.front()) || !std::all_of(s.begin() + 1, s.end(), is_rest)) {
    fail(field,
         "must be a name of letters, digits and '_' not starting with a digit, got " + describe(n));
  }
  if (s.size() > kMaxLength) {
    fail(field, "must be at most " + std::to_string(kMaxLength) + " characters long");
  }
  return s;
}

void YamlContext::requireSequence(const Field& field) const {
  if (!field.node.IsSequence()) {
    fail(field, "expected a list, got " + describe(field.node));
  }
}

MapView::MapView(const YamlContext& ctx, const Field& field,
                 const std::vector<std::string_view>& allowed)
    : ctx_(&ctx),
      node_(field.node),
      path_(field.path),
      line_(field.line > 0 ? field.line : YamlContext::lineOf(field.node)) {
  if (!node_.IsMap()) {
    ctx.fail(field, "expected a map, got " + describe(node_));
  }
  for (const auto& pair : node_) {
    // Copies: yaml-cpp's iterator hands out temporaries.
    const YAML::Node key = pair.first;
    const YAML::Node value = pair.second;
    if (!key.IsScalar()) {
      ctx.fail(key, path_, "keys must be plain names, got " + describe(key));
    }
    const std::string& name = key.Scalar();
    const std::string child = joinPath(path_, name);
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const std::string_view a : allowed) {
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      ctx.fail(key, child, "unknown key (expected one of: " + list + ")");
    }
    for (const Entry& seen : entries_) {
      if (seen.key == name) {
        ctx.fail(key, child, "duplicate key (first at line " + std::to_string(seen.key_line) + ")");
      }
    }
    entries_.push_back(Entry{name, value, YamlContext::lineOf(key)});
  }
}

std::optional<Field> MapView::find(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) {
      return Field{e.value, childPath(key), e.key_line};
    }
  }
  return std::nullopt;
}

Field MapView::require(std::string_view key) const {
  std::optional<Field> f = find(key);
  if (!f) {
    ctx_->fail(line_, childPath(key), "missing");
  }
  return *f;
}

std::string MapView::childPath(std::string_view key) const {
  return joinPath(path_, key);
}

std::string readConfigFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(
        name, 0, "",
        std::filesystem::exists(path, ec) ? "not a regular file" : "cannot open: no such file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(name, 0, "", std::string("cannot open: ") + std::strerror(errno));
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw ConfigError(name, 0, "", std::string("cannot read: ") + std::strerror(errno));
  }
  return text;
}

YAML::Node parseDocument(std::string_view text, const std::string& name) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                      "YAML syntax error: " + e.msg);
  }
}

}  // namespace skillsynth::hal::detail
