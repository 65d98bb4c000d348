#include "tools/batch/sweep_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace shoal::batch {
namespace {

constexpr const char* kDefaultSeedPath = "simulation.seed";

// The TOML text of a value, for error messages.
std::string NodeText(const toml::node& node) {
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

// Rejects keys of `table` outside `allowed`, suggesting the nearest allowed one.
void CheckKeys(const toml::table& table,
               const std::vector<std::string>& allowed,
               const std::string& what,
               const std::string& file) {
  for (const auto& [key, node] : table) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
    const std::string nearest = NearestName(key.str(), allowed);
    std::string list;
    for (size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
    const SourceLocation where{file, static_cast<int>(key.source().begin.line),
                               static_cast<int>(key.source().begin.column)};
    throw InputError(
        where.line > 0 ? where : LocationOf(node, file),
        fmt::format("{}: unknown key '{}'{}; allowed: {}", what, key.str(),
                    nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest), list));
  }
}

// Reads an integer entry, requiring it to lie in [lo, hi].
int64_t ReadInteger(const toml::node& node,
                    const std::string& what,
                    int64_t lo,
                    int64_t hi,
                    const std::string& file) {
  const auto value = node.value_exact<int64_t>();
  if (!value) {
    throw InputError(LocationOf(node, file), fmt::format("{} must be an integer", what));
  }
  if (*value < lo || *value > hi) {
    throw InputError(LocationOf(node, file),
                     fmt::format("{} = {}; must be in [{}, {}]", what, *value, lo, hi));
  }
  return *value;
}

double ReadReal(const toml::node& node, const std::string& what, const std::string& file) {
  const auto value = node.value<double>();  // integers are accepted as reals
  if (!value || !node.is_number()) {
    throw InputError(LocationOf(node, file), fmt::format("{} must be a number", what));
  }
  if (!std::isfinite(*value)) {
    throw InputError(LocationOf(node, file), fmt::format("{} = {}; must be finite", what, *value));
  }
  return *value;
}

// Converts one value of a `values` list to the type of the swept key.
SweepValue ConvertValue(const toml::node& node,
                        toml::node_type target,
                        const std::string& path,
                        const std::string& file) {
  const SourceLocation where = LocationOf(node, file);
  switch (target) {
    case toml::node_type::integer:
      if (const auto v = node.value_exact<int64_t>()) return *v;
      throw InputError(where, fmt::format("sweep path '{}' holds an integer in the scene; value "
                                          "{} is not an integer",
                                          path, NodeText(node)));
    case toml::node_type::floating_point:
      if (node.is_number()) return ReadReal(node, fmt::format("value of '{}'", path), file);
      throw InputError(where, fmt::format("sweep path '{}' holds a real number in the scene; "
                                          "value {} is not a number",
                                          path, NodeText(node)));
    case toml::node_type::boolean:
      if (const auto v = node.value_exact<bool>()) return *v;
      throw InputError(where, fmt::format("sweep path '{}' holds a boolean in the scene; value "
                                          "{} is not true/false",
                                          path, NodeText(node)));
    case toml::node_type::string:
      if (const auto v = node.value_exact<std::string>()) return *v;
      throw InputError(where, fmt::format("sweep path '{}' holds a string in the scene; value {} "
                                          "is not a string",
                                          path, NodeText(node)));
    default:
      break;
  }
  SHOAL_CHECK(false) << "unexpected target type for " << path;
  return int64_t{0};
}

// Values of a `linear` or `log` range, converted to the target type.
std::vector<SweepValue> ReadRange(const toml::node& range_node,
                                  bool log,
                                  const TomlPath& path,
                                  const std::string& file) {
  const std::string what =
      fmt::format("sweep path '{}': {} range", path.text, log ? "log" : "linear");
  const toml::table* range = range_node.as_table();
  if (!range) {
    throw InputError(
        LocationOf(range_node, file),
        fmt::format("{} must be a table {{ start = ..., stop = ..., count = ... }}", what));
  }
  CheckKeys(*range, {"start", "stop", "count"}, what, file);
  for (const char* key : {"start", "stop", "count"}) {
    if (!range->get(key)) {
      throw InputError(LocationOf(range_node, file), fmt::format("{}: missing '{}'", what, key));
    }
  }
  const toml::node& start_node = *range->get("start");
  const toml::node& stop_node = *range->get("stop");
  const double start = ReadReal(start_node, what + " start", file);
  const double stop = ReadReal(stop_node, what + " stop", file);
  const int count = static_cast<int>(ReadInteger(*range->get("count"), what + " count", 1,
                                                 static_cast<int64_t>(kMaxSweepPoints), file));
  if (count == 1 && start != stop) {
    throw InputError(
        LocationOf(*range->get("count"), file),
        fmt::format("{}: count = 1 but start != stop; use count >= 2 or a values list", what));
  }
  if (path.target_type != toml::node_type::integer &&
      path.target_type != toml::node_type::floating_point) {
    throw InputError(
        LocationOf(range_node, file),
        fmt::format("{}: the key holds a {} in the scene; ranges need a numeric key "
                    "(use a values list)",
                    what, path.target_type == toml::node_type::string ? "string" : "boolean"));
  }
  if (log && (start <= 0.0 || stop <= 0.0)) {
    const toml::node& bad = start <= 0.0 ? start_node : stop_node;
    throw InputError(LocationOf(bad, file),
                     fmt::format("{}: start = {}, stop = {}; both must be > 0", what,
                                 FormatReal(start), FormatReal(stop)));
  }
  const std::vector<double> reals =
      log ? LogRange(start, stop, count) : LinearRange(start, stop, count);
  std::vector<SweepValue> values;
  if (path.target_type == toml::node_type::floating_point) {
    values.assign(reals.begin(), reals.end());
    return values;
  }
  // Integer key: a linear range must hit integers exactly; a log range is rounded to the
  // nearest integers, which must stay distinct.
  for (size_t i = 0; i < reals.size(); ++i) {
    const double rounded = std::round(reals[i]);
    if (!log && rounded != reals[i]) {
      throw InputError(LocationOf(range_node, file),
                       fmt::format("{}: '{}' is an integer key but value #{} is {} (choose start, "
                                   "stop and count so that the step is a whole number)",
                                   what, path.text, i, FormatReal(reals[i])));
    }
    if (std::fabs(rounded) > 9.0e15) {
      throw InputError(
          LocationOf(range_node, file),
          fmt::format("{}: value {} is too large for an integer key", what, FormatReal(reals[i])));
    }
    const auto v = static_cast<int64_t>(rounded);
    if (!values.empty() && std::get<int64_t>(values.back()) == v) {
      throw InputError(LocationOf(range_node, file),
                       fmt::format("{}: integer key '{}' gets the value {} twice after rounding; "
                                   "use fewer points",
                                   what, path.text, v));
    }
    values.emplace_back(v);
  }
  return values;
}

SweepParameter ReadParameter(const toml::node& node,
                             size_t number,
                             const toml::table& scene,
                             const std::string& file) {
  const toml::table* table = node.as_table();
  const std::string what = fmt::format("[[sweep.parameter]] #{}", number + 1);
  if (!table) {
    throw InputError(LocationOf(node, file), what + " must be a table");
  }
  CheckKeys(*table, {"path", "values", "linear", "log"}, what, file);
  const toml::node* path_node = table->get("path");
  if (!path_node || !path_node->is_string()) {
    throw InputError(path_node ? LocationOf(*path_node, file) : LocationOf(node, file),
                     what + ": needs path = \"dotted.key\" (a string)");
  }
  SweepParameter parameter;
  parameter.where = LocationOf(*path_node, file);
  const std::string path_text = *path_node->value<std::string>();
  if (path_text == "sweep" || path_text.rfind("sweep.", 0) == 0) {
    throw InputError(parameter.where, "a sweep cannot vary its own [sweep] section");
  }
  parameter.path = ResolveTomlPath(scene, path_text, parameter.where);

  const int sources = (table->contains("values") ? 1 : 0) + (table->contains("linear") ? 1 : 0) +
                      (table->contains("log") ? 1 : 0);
  if (sources != 1) {
    throw InputError(LocationOf(node, file),
                     fmt::format("{} ('{}'): give exactly one of values = [...], linear = {{...}}, "
                                 "log = {{...}} (found {})",
                                 what, path_text, sources));
  }
  if (const toml::node* values_node = table->get("values")) {
    const toml::array* values = values_node->as_array();
    if (!values || values->empty()) {
      throw InputError(LocationOf(*values_node, file),
                       fmt::format("sweep path '{}': values must be a non-empty array", path_text));
    }
    for (const toml::node& v : *values) {
      parameter.values.push_back(ConvertValue(v, parameter.path.target_type, path_text, file));
    }
  } else if (const toml::node* linear = table->get("linear")) {
    parameter.values = ReadRange(*linear, false, parameter.path, file);
  } else {
    parameter.values = ReadRange(*table->get("log"), true, parameter.path, file);
  }
  return parameter;
}

}  // namespace

const char* ToString(SweepMode mode) { return mode == SweepMode::kZip ? "zip" : "product"; }

size_t SweepSpec::num_combinations() const {
  if (parameters.empty()) return 1;
  if (mode == SweepMode::kZip) return parameters.front().values.size();
  size_t n = 1;
  for (const SweepParameter& p : parameters) n *= p.values.size();
  return n;
}

std::vector<double> LinearRange(double start, double stop, int count) {
  SHOAL_CHECK(count >= 1) << count;
  std::vector<double> values(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
    values[i] = start + (stop - start) * t;
  }
  values.back() = stop;
  return values;
}

std::vector<double> LogRange(double start, double stop, int count) {
  SHOAL_CHECK(count >= 1 && start > 0.0 && stop > 0.0) << start << " " << stop << " " << count;
  std::vector<double> values(static_cast<size_t>(count));
  const double log_start = std::log(start);
  const double log_stop = std::log(stop);
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
    values[i] = std::exp(log_start + (log_stop - log_start) * t);
  }
  values.front() = start;
  values.back() = stop;
  return values;
}

SweepSpec ParseSweepSpec(const toml::table& scene, const std::string& file) {
  const toml::node* sweep_node = scene.get("sweep");
  if (!sweep_node) {
    throw InputError(SourceLocation{file, 0, 0},
                     "no [sweep] section: a batch needs [[sweep.parameter]] entries or "
                     "sweep.replicates (see docs/cluster.md)");
  }
  const toml::table* sweep = sweep_node->as_table();
  if (!sweep) throw InputError(LocationOf(*sweep_node, file), "sweep must be a table [sweep]");
  CheckKeys(*sweep, {"mode", "replicates", "seeds", "seed", "seed_path", "parameter", "plot"},
            "[sweep]", file);

  SweepSpec spec;
  spec.file = file;
  if (const toml::node* mode = sweep->get("mode")) {
    const auto text = mode->value_exact<std::string>();
    if (text == "product") {
      spec.mode = SweepMode::kProduct;
    } else if (text == "zip") {
      spec.mode = SweepMode::kZip;
    } else {
      throw InputError(
          LocationOf(*mode, file),
          fmt::format("sweep.mode = {}; must be \"product\" or \"zip\"", NodeText(*mode)));
    }
  }

  // Parameters, in file order.
  if (const toml::node* params = sweep->get("parameter")) {
    const toml::array* array = params->as_array();
    if (!array) {
      throw InputError(LocationOf(*params, file),
                       "sweep.parameter must be an array of tables: write [[sweep.parameter]]");
    }
    std::set<std::string> seen;
    for (size_t i = 0; i < array->size(); ++i) {
      SweepParameter p = ReadParameter(*array->get(i), i, scene, file);
      if (!seen.insert(p.path.text).second) {
        throw InputError(p.where, fmt::format("sweep path '{}' is swept twice", p.path.text));
      }
      spec.parameters.push_back(std::move(p));
    }
  }
  if (spec.mode == SweepMode::kZip) {
    for (const SweepParameter& p : spec.parameters) {
      if (p.values.size() != spec.parameters.front().values.size()) {
        throw InputError(
            p.where,
            fmt::format("zip mode needs equal lengths: '{}' has {} values, '{}' has {}",
                        spec.parameters.front().path.text, spec.parameters.front().values.size(),
                        p.path.text, p.values.size()));
      }
    }
  }

  // Replicates and seeds.
  const toml::node* replicates = sweep->get("replicates");
  const toml::node* seeds = sweep->get("seeds");
  if (replicates && seeds) {
    throw InputError(
        LocationOf(*seeds, file),
        "give either sweep.replicates (derived seeds) or sweep.seeds (explicit), not both");
  }
  if (replicates) {
    spec.replicates = static_cast<int>(ReadInteger(*replicates, "sweep.replicates", 1,
                                                   static_cast<int64_t>(kMaxSweepPoints), file));
  }
  if (seeds) {
    const toml::array* array = seeds->as_array();
    if (!array || array->empty()) {
      throw InputError(LocationOf(*seeds, file),
                       "sweep.seeds must be a non-empty array of integers");
    }
    for (const toml::node& s : *array) {
      spec.explicit_seeds.push_back(
          ReadInteger(s, "sweep.seeds entry", 0, std::numeric_limits<int64_t>::max(), file));
    }
    spec.replicates = static_cast<int>(spec.explicit_seeds.size());
  }
  const toml::node* seed_path = sweep->get("seed_path");
  const toml::node* seed = sweep->get("seed");
  if (seed_path) {
    const auto text = seed_path->value_exact<std::string>();
    if (!text) throw InputError(LocationOf(*seed_path, file), "sweep.seed_path must be a string");
    spec.seed_path = ResolveTomlPath(scene, *text, LocationOf(*seed_path, file));
  } else {
    // The scene format's seed key; written into every point scene even when the base scene
    // leaves it at its default.
    TomlPath path{kDefaultSeedPath, {}, toml::node_type::integer};
    for (const std::string& key : {std::string("simulation"), std::string("seed")}) {
      path.steps.push_back(PathStep{false, key, 0});
    }
    if (const toml::node* simulation = scene.get("simulation");
        simulation && !simulation->is_table()) {
      throw InputError(LocationOf(*simulation, file), "simulation must be a table [simulation]");
    }
    if (const toml::node* existing = NodeAtPath(scene, path)) path.target_type = existing->type();
    spec.seed_path = path;
  }
  if (spec.seed_path->target_type != toml::node_type::integer) {
    const toml::node* at = seed_path ? seed_path : NodeAtPath(scene, *spec.seed_path);
    throw InputError(
        LocationOf(*at, file),
        fmt::format("seed key '{}' must hold an integer in the scene", spec.seed_path->text));
  }
  for (const SweepParameter& p : spec.parameters) {
    if (p.path.text == spec.seed_path->text) {
      throw InputError(p.where, fmt::format("'{}' receives each run's seed (sweep.seed_path); use "
                                            "sweep.seeds = [...] to choose seeds",
                                            p.path.text));
    }
  }
  if (seed) {
    spec.base_seed = static_cast<uint64_t>(
        ReadInteger(*seed, "sweep.seed", 0, std::numeric_limits<int64_t>::max(), file));
  } else if (const toml::node* existing = NodeAtPath(scene, *spec.seed_path)) {
    spec.base_seed = static_cast<uint64_t>(*existing->value<int64_t>());
  }

  // Plot request.
  if (const toml::node* plot_node = sweep->get("plot")) {
    const toml::table* plot = plot_node->as_table();
    if (!plot)
      throw InputError(LocationOf(*plot_node, file), "sweep.plot must be a table [sweep.plot]");
    CheckKeys(*plot, {"x", "y"}, "[sweep.plot]", file);
    const toml::node* x = plot->get("x");
    const toml::node* y = plot->get("y");
    if (!x || !x->is_string() || !y || !y->is_string()) {
      throw InputError(LocationOf(*plot_node, file),
                       "[sweep.plot] needs x = \"<swept path>\" and y = \"<metric column>\"");
    }
    SweepPlot request{*x->value<std::string>(), *y->value<std::string>(), LocationOf(*y, file)};
    std::vector<std::string> swept;
    for (const SweepParameter& p : spec.parameters) swept.push_back(p.path.text);
    if (std::find(swept.begin(), swept.end(), request.x) == swept.end()) {
      const std::string nearest = NearestName(request.x, swept);
      throw InputError(
          LocationOf(*x, file),
          fmt::format("sweep.plot.x = '{}' is not a swept path{}", request.x,
                      nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest)));
    }
    spec.plot = request;
  }

  if (spec.parameters.empty() && spec.replicates == 1) {
    throw InputError(
        LocationOf(*sweep_node, file),
        "[sweep] varies nothing: add [[sweep.parameter]] entries or sweep.replicates > 1");
  }
  // Guard against absurd sizes before multiplying further.
  long double total = spec.replicates;
  if (spec.mode == SweepMode::kProduct) {
    for (const SweepParameter& p : spec.parameters)
      total *= static_cast<long double>(p.values.size());
  } else if (!spec.parameters.empty()) {
    total *= static_cast<long double>(spec.parameters.front().values.size());
  }
  if (total > static_cast<long double>(kMaxSweepPoints)) {
    throw InputError(LocationOf(*sweep_node, file),
                     fmt::format("the sweep describes {:.0f} runs; at most {} are allowed",
                                 static_cast<double>(total), kMaxSweepPoints));
  }
  return spec;
}

}  // namespace shoal::batch
