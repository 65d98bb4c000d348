#include "engine/internal/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace shoal::engine::internal {

std::string FormatNumber(double v) { return fmt::format("{}", v); }

std::string Range::Describe(std::string_view unit) const {
  const std::string u = unit.empty() ? "" : " " + std::string(unit);
  const bool has_lo = lo > -1e307;
  const bool has_hi = hi < 1e307;
  if (has_lo && has_hi && !lo_open && !hi_open)
    return FormatNumber(lo) + u + " to " + FormatNumber(hi) + u;
  std::string s;
  if (has_lo) s += (lo_open ? "> " : ">= ") + FormatNumber(lo) + u;
  if (has_hi) {
    if (!s.empty()) s += " and ";
    s += (hi_open ? "< " : "<= ") + FormatNumber(hi) + u;
  }
  return s.empty() ? "any number" : s;
}

int EditDistance(std::string_view a, std::string_view b) {
  // Two-row dynamic programme over prefixes of a and b.
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best_distance <= limit ? best : std::string();
}

std::string_view DescribeType(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

namespace {
// A short rendering of a value for messages: strings quoted, numbers as written.
std::string Render(const toml::node& node) {
  if (node.is_string()) return "\"" + node.as_string()->get() + "\"";
  if (node.is_integer()) return std::to_string(node.as_integer()->get());
  if (node.is_floating_point()) return FormatNumber(node.as_floating_point()->get());
  if (node.is_boolean()) return node.as_boolean()->get() ? "true" : "false";
  return std::string(DescribeType(node));
}
}  // namespace

TomlTable::TomlTable(const toml::table& table,
                     std::shared_ptr<const std::string> file,
                     std::string path,
                     KeyLocations* loc)
    : table_(&table),
      file_(std::move(file)),
      path_(std::move(path)),
      loc_(loc),
      known_(std::make_shared<std::set<std::string, std::less<>>>()) {
  if (loc_ != nullptr) loc_->table = At(table.source());
}

SourceLocation TomlTable::At(const toml::source_region& region) const {
  SourceLocation where;
  // A value set by `--set` carries that option as its source (engine/scene_overrides.h).
  where.file = region.path && !region.path->empty() && *region.path != *file_ ? *region.path
                                                                             : *file_;
  where.line = static_cast<int>(region.begin.line);
  where.column = static_cast<int>(region.begin.column);
  if (where.file.rfind("--set ", 0) == 0) where.line = where.column = 0;  // the option itself
  return where;
}

SourceLocation TomlTable::Where() const { return At(table_->source()); }

SourceLocation TomlTable::Where(std::string_view key) const {
  if (const toml::node* node = table_->get(key)) return At(node->source());
  return Where();
}

std::string TomlTable::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

InputError TomlTable::Error(std::string_view key, const std::string& message) const {
  return InputError(Where(key), KeyPath(key) + ": " + message);
}

InputError TomlTable::TableError(const std::string& message) const {
  return InputError(Where(), (path_.empty() ? std::string("scene") : path_) + ": " + message);
}

const toml::node* TomlTable::Find(std::string_view key) {
  known_->emplace(key);
  return table_->get(key);
}

void TomlTable::Record(std::string_view key, const toml::node& node) {
  if (loc_ != nullptr) loc_->keys[std::string(key)] = At(node.source());
}

bool TomlTable::Has(std::string_view key) { return Find(key) != nullptr; }

void TomlTable::ThrowType(std::string_view key,
                          const toml::node& node,
                          std::string_view expected) const {
  throw Error(key, "expected " + std::string(expected) + ", got " +
                       std::string(DescribeType(node)) +
                       (node.is_value() ? " (" + Render(node) + ")" : ""));
}

void TomlTable::CheckRange(std::string_view key,
                           double v,
                           const Range& range,
                           std::string_view unit) const {
  if (!std::isfinite(v))
    throw Error(key, "value " + FormatNumber(v) + " is not a finite number");
  if (!range.Contains(v)) {
    const std::string u = unit.empty() ? "" : " " + std::string(unit);
    throw Error(key, "value " + FormatNumber(v) + u + " is out of range; allowed: " +
                         range.Describe(unit));
  }
}

double TomlTable::CheckedNumber(std::string_view key,
                                const toml::node& node,
                                const Range& range,
                                std::string_view unit) const {
  double v = 0.0;
  if (node.is_integer()) {
    v = static_cast<double>(node.as_integer()->get());
  } else if (node.is_floating_point()) {
    v = node.as_floating_point()->get();
  } else {
    ThrowType(key, node, "a number");
  }
  CheckRange(key, v, range, unit);
  return v;
}

double TomlTable::Number(std::string_view key,
                         double fallback,
                         const Range& range,
                         std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  const double v = CheckedNumber(key, *node, range, unit);
  Record(key, *node);
  return v;
}

double TomlTable::RequiredNumber(std::string_view key, const Range& range, std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr)
    throw TableError("missing required key '" + std::string(key) + "' (a number, " +
                     range.Describe(unit) + ")");
  const double v = CheckedNumber(key, *node, range, unit);
  Record(key, *node);
  return v;
}

std::optional<double> TomlTable::NumberOrAuto(std::string_view key,
                                              std::optional<double> fallback,
                                              const Range& range,
                                              std::string_view unit) {
  return NumberOrWord(key, "auto", fallback, range, unit);
}

std::optional<double> TomlTable::NumberOrWord(std::string_view key,
                                              std::string_view word,
                                              std::optional<double> fallback,
                                              const Range& range,
                                              std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (node->is_string()) {
    if (node->as_string()->get() != word)
      throw Error(key, "expected a number or \"" + std::string(word) + "\", got " + Render(*node));
    Record(key, *node);
    return std::nullopt;
  }
  if (!node->is_number()) ThrowType(key, *node, "a number or \"" + std::string(word) + "\"");
  const double v = CheckedNumber(key, *node, range, unit);
  Record(key, *node);
  return v;
}

long long TomlTable::Integer(std::string_view key, long long fallback, long long lo, long long hi) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (!node->is_integer()) ThrowType(key, *node, "an integer");
  const long long v = node->as_integer()->get();
  if (v < lo || v > hi)
    throw Error(key, "value " + std::to_string(v) + " is out of range; allowed: " +
                         std::to_string(lo) + " to " + std::to_string(hi));
  Record(key, *node);
  return v;
}

bool TomlTable::Bool(std::string_view key, bool fallback) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean()) ThrowType(key, *node, "a boolean (true or false)");
  Record(key, *node);
  return node->as_boolean()->get();
}

std::string TomlTable::String(std::string_view key, const std::string& fallback) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) ThrowType(key, *node, "a string");
  Record(key, *node);
  return node->as_string()->get();
}

std::string TomlTable::RequiredString(std::string_view key) {
  if (table_->get(key) == nullptr) {
    known_->emplace(key);
    throw TableError("missing required key '" + std::string(key) + "' (a string)");
  }
  return String(key, "");
}

Eigen::Vector3d TomlTable::Vec3(std::string_view key,
                                const Eigen::Vector3d& fallback,
                                const Range& range,
                                std::string_view unit) {
  if (auto v = OptionalVec3(key, range, unit)) return *v;
  return fallback;
}

std::optional<Eigen::Vector3d> TomlTable::OptionalVec3(std::string_view key,
                                                       const Range& range,
                                                       std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr) return std::nullopt;
  const toml::array* array = node->as_array();
  if (array == nullptr) ThrowType(key, *node, "an array of 3 numbers [x, y, z]");
  if (array->size() != 3)
    throw Error(key, "expected 3 numbers [x, y, z], got " + std::to_string(array->size()));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = CheckedNumber(key, *array->get(i), range, unit);
  Record(key, *node);
  return v;
}

std::optional<Eigen::Vector3d> TomlTable::Vec3OrAuto(std::string_view key,
                                                     const Range& range,
                                                     std::string_view unit) {
  const toml::node* node = Find(key);
  if (node != nullptr && node->is_string()) {
    if (node->as_string()->get() != "auto")
      throw Error(key, "expected [x, y, z] or \"auto\", got " + Render(*node));
    Record(key, *node);
    return std::nullopt;
  }
  return OptionalVec3(key, range, unit);
}

std::vector<double> TomlTable::NumberList(std::string_view key,
                                          const Range& range,
                                          std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr) return {};
  const toml::array* array = node->as_array();
  if (array == nullptr) ThrowType(key, *node, "an array of numbers");
  std::vector<double> values;
  for (const toml::node& element : *array) values.push_back(CheckedNumber(key, element, range, unit));
  Record(key, *node);
  return values;
}

std::vector<Eigen::Vector3d> TomlTable::Vec3List(std::string_view key,
                                                 const Range& range,
                                                 std::string_view unit) {
  const toml::node* node = Find(key);
  if (node == nullptr) return {};
  const toml::array* array = node->as_array();
  if (array == nullptr) ThrowType(key, *node, "an array of [x, y, z] points");
  std::vector<Eigen::Vector3d> points;
  for (const toml::node& element : *array) {
    const toml::array* point = element.as_array();
    if (point == nullptr || point->size() != 3)
      throw InputError(At(element.source()),
                       KeyPath(key) + ": expected a point [x, y, z] of 3 numbers, got " +
                           (point ? std::to_string(point->size()) + " elements"
                                  : std::string(DescribeType(element))));
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = CheckedNumber(key, *point->get(i), range, unit);
    points.push_back(p);
  }
  Record(key, *node);
  return points;
}

std::vector<std::string> TomlTable::StringList(std::string_view key) {
  const toml::node* node = Find(key);
  if (node == nullptr) return {};
  const toml::array* array = node->as_array();
  if (array == nullptr) ThrowType(key, *node, "an array of strings");
  std::vector<std::string> values;
  for (const toml::node& element : *array) {
    if (!element.is_string()) ThrowType(key, element, "a string in the array");
    values.push_back(element.as_string()->get());
  }
  Record(key, *node);
  return values;
}

std::optional<TomlTable> TomlTable::Table(std::string_view key,
                                          std::string path,
                                          KeyLocations* loc) {
  const toml::node* node = Find(key);
  if (node == nullptr) {
    if (loc != nullptr) loc->table = Where();
    return std::nullopt;
  }
  const toml::table* table = node->as_table();
  if (table == nullptr) ThrowType(key, *node, "a table");
  Record(key, *node);
  return TomlTable(*table, file_, std::move(path), loc);
}

std::vector<const toml::table*> TomlTable::TableArray(std::string_view key) {
  const toml::node* node = Find(key);
  if (node == nullptr) return {};
  const toml::array* array = node->as_array();
  if (array == nullptr)
    ThrowType(key, *node, "an array of tables (write each entry as [[" + KeyPath(key) + "]])");
  std::vector<const toml::table*> tables;
  for (const toml::node& element : *array) {
    const toml::table* table = element.as_table();
    if (table == nullptr)
      throw InputError(At(element.source()), KeyPath(key) + ": expected a table, got " +
                                                 std::string(DescribeType(element)));
    tables.push_back(table);
  }
  Record(key, *node);
  return tables;
}

TomlTable TomlTable::Child(const toml::table& table, std::string path, KeyLocations* loc) const {
  return TomlTable(table, file_, std::move(path), loc);
}

void TomlTable::RejectUnknownKeys() const {
  // Report the earliest unknown key in the file (tables iterate in key order, not file order).
  const toml::key* first = nullptr;
  for (auto&& [key, node] : *table_) {
    if (known_->count(key.str()) != 0) continue;
    const auto& a = key.source().begin;
    if (first == nullptr || a.line < first->source().begin.line ||
        (a.line == first->source().begin.line && a.column < first->source().begin.column))
      first = &key;
  }
  if (first == nullptr) return;
  std::vector<std::string> known(known_->begin(), known_->end());
  std::string where = "[" + path_ + "]";
  if (path_.empty()) where = "the top level";
  if (path_.find('\'') != std::string::npos) where = path_;  // "device 'D1'"
  std::string message = "unknown key '" + std::string(first->str()) + "' in " + where;
  if (std::string best = ClosestMatch(first->str(), known); !best.empty())
    message += "; did you mean '" + best + "'?";
  else
    message += ".";
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  message += " Known keys: " + list + ".";
  throw InputError(At(first->source()), message);
}

}  // namespace shoal::engine::internal
