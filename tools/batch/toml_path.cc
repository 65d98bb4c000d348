#include "tools/batch/toml_path.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

namespace shoal::batch {
namespace {

std::vector<std::string> SplitDots(std::string_view text) {
  std::vector<std::string> parts;
  size_t begin = 0;
  while (true) {
    const size_t dot = text.find('.', begin);
    parts.emplace_back(text.substr(begin, dot == std::string_view::npos ? dot : dot - begin));
    if (dot == std::string_view::npos) break;
    begin = dot + 1;
  }
  return parts;
}

std::string Join(const std::vector<std::string>& parts, size_t count) {
  std::string out;
  for (size_t i = 0; i < count; ++i) out += (i ? "." : "") + parts[i];
  return out;
}

std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string nearest = NearestName(name, candidates);
  if (!nearest.empty()) return fmt::format(" (did you mean '{}'?)", nearest);
  if (candidates.empty()) return "";
  std::string list;
  for (size_t i = 0; i < candidates.size() && i < 12; ++i) list += (i ? ", " : "") + candidates[i];
  if (candidates.size() > 12) list += ", ...";
  return fmt::format(" (it has: {})", list);
}

const char* TypeName(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a real number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

bool ParseIndex(std::string_view text, size_t& index) {
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), index);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// Resolves one segment inside an array: index, element name, or vector component.
size_t ResolveInArray(const toml::array& array,
                      const std::string& segment,
                      const std::string& where_text,
                      const std::string& prefix,
                      const SourceLocation& where) {
  size_t index = 0;
  if (ParseIndex(segment, index)) {
    if (index >= array.size()) {
      throw InputError(where, fmt::format("{}: index {} is out of range: '{}' has {} entries",
                                          where_text, index, prefix, array.size()));
    }
    return index;
  }
  std::vector<std::string> names;
  std::vector<size_t> matches;
  for (size_t i = 0; i < array.size(); ++i) {
    const toml::table* element = array.get(i)->as_table();
    if (!element) continue;
    if (const auto name = (*element)["name"].value<std::string>()) {
      names.push_back(*name);
      if (*name == segment) matches.push_back(i);
    }
  }
  if (matches.size() == 1) return matches[0];
  if (matches.size() > 1) {
    throw InputError(where,
                     fmt::format("{}: {} entries of '{}' are named '{}'; address one by "
                                 "index ({}.{})",
                                 where_text, matches.size(), prefix, segment, prefix, matches[0]));
  }
  const bool numeric_vector =
      (array.size() == 2 || array.size() == 3) &&
      std::all_of(array.begin(), array.end(), [](const toml::node& n) { return n.is_number(); });
  if (numeric_vector) {
    static const std::string kAxes[] = {"x", "y", "z"};
    for (size_t i = 0; i < array.size(); ++i) {
      if (segment == kAxes[i]) return i;
    }
    std::vector<std::string> axes(kAxes, kAxes + array.size());
    throw InputError(
        where, fmt::format("{}: '{}' is a vector of {} numbers; no component '{}'{}", where_text,
                           prefix, array.size(), segment, DidYouMean(segment, axes)));
  }
  if (names.empty()) {
    throw InputError(where, fmt::format("{}: '{}' is an array of {} entries without names; "
                                        "use an index 0..{} instead of '{}'",
                                        where_text, prefix, array.size(),
                                        array.size() ? array.size() - 1 : 0, segment));
  }
  throw InputError(where, fmt::format("{}: no entry of '{}' is named '{}'{}", where_text, prefix,
                                      segment, DidYouMean(segment, names)));
}

}  // namespace

SourceLocation LocationOf(const toml::node& node, const std::string& file) {
  return SourceLocation{file, static_cast<int>(node.source().begin.line),
                        static_cast<int>(node.source().begin.column)};
}

std::string NearestName(std::string_view name, const std::vector<std::string>& candidates) {
  // Levenshtein distance, one row at a time.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  const size_t limit = std::max<size_t>(2, name.size() / 3);
  std::string best;
  size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const size_t d = distance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

TomlPath ResolveTomlPath(const toml::table& root,
                         std::string_view dotted,
                         const SourceLocation& where) {
  TomlPath path;
  path.text = std::string(dotted);
  const std::string where_text = fmt::format("sweep path '{}'", dotted);
  const std::vector<std::string> segments = SplitDots(dotted);
  const toml::node* node = &root;
  for (size_t s = 0; s < segments.size(); ++s) {
    const std::string& segment = segments[s];
    const std::string prefix = Join(segments, s);
    if (segment.empty()) {
      throw InputError(where, fmt::format("{}: empty segment (paths look like 'tank.conductivity')",
                                          where_text));
    }
    PathStep step;
    if (const toml::table* table = node->as_table()) {
      const toml::node* child = table->get(segment);
      if (!child) {
        std::vector<std::string> keys;
        for (const auto& [key, value] : *table) keys.emplace_back(key.str());
        const std::string place =
            s == 0 ? "at the top level of the scene" : fmt::format("in '{}'", prefix);
        throw InputError(where, fmt::format("{}: no key '{}' {}{}", where_text, segment, place,
                                            DidYouMean(segment, keys)));
      }
      step.key = segment;
      node = child;
    } else if (const toml::array* array = node->as_array()) {
      step.is_index = true;
      step.index = ResolveInArray(*array, segment, where_text, prefix, where);
      node = array->get(step.index);
    } else {
      throw InputError(where, fmt::format("{}: '{}' is {}, it has no member '{}'", where_text,
                                          prefix, TypeName(node->type()), segment));
    }
    path.steps.push_back(std::move(step));
  }
  const toml::node_type type = node->type();
  if (type != toml::node_type::integer && type != toml::node_type::floating_point &&
      type != toml::node_type::boolean && type != toml::node_type::string) {
    throw InputError(where, fmt::format("{}: names {}; a sweep varies one number, boolean or "
                                        "string (e.g. '{}.<key>')",
                                        where_text, TypeName(type), dotted));
  }
  path.target_type = type;
  return path;
}

const toml::node* NodeAtPath(const toml::table& root, const TomlPath& path) {
  const toml::node* node = &root;
  for (const PathStep& step : path.steps) {
    if (step.is_index) {
      const toml::array* array = node->as_array();
      if (!array || step.index >= array->size()) return nullptr;
      node = array->get(step.index);
    } else {
      const toml::table* table = node->as_table();
      if (!table) return nullptr;
      node = table->get(step.key);
      if (!node) return nullptr;
    }
  }
  return node;
}

void AssignAtPath(toml::table& root, const TomlPath& path, const SweepValue& value) {
  SHOAL_CHECK(!path.steps.empty()) << "empty sweep path";
  toml::node* parent = &root;
  for (size_t s = 0; s + 1 < path.steps.size(); ++s) {
    const PathStep& step = path.steps[s];
    if (step.is_index) {
      toml::array* array = parent->as_array();
      SHOAL_CHECK(array && step.index < array->size()) << path.text;
      parent = array->get(step.index);
    } else {
      toml::table* table = parent->as_table();
      SHOAL_CHECK(table && table->get(step.key)) << path.text;
      parent = table->get(step.key);
    }
  }
  const PathStep& last = path.steps.back();
  std::visit(
      [&](const auto& v) {
        if (last.is_index) {
          toml::array* array = parent->as_array();
          SHOAL_CHECK(array && last.index < array->size()) << path.text;
          array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(last.index), v);
        } else {
          toml::table* table = parent->as_table();
          SHOAL_CHECK(table) << path.text;
          table->insert_or_assign(last.key, v);
        }
      },
      value);
}

}  // namespace shoal::batch
