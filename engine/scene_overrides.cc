#include "engine/scene_overrides.h"

#include <cctype>

#include "common/error.h"

namespace shoal::engine {
namespace {

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool IsIndex(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

SceneOverride ParseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--set " + text + ": expected key=value, e.g. field.cell_size=0.005");
  }
  SceneOverride o{text.substr(0, eq), text.substr(eq + 1)};
  while (!o.key.empty() && std::isspace(static_cast<unsigned char>(o.key.back()))) o.key.pop_back();
  while (!o.value.empty() && std::isspace(static_cast<unsigned char>(o.value.front()))) {
    o.value.erase(o.value.begin());
  }
  return o;
}

void ApplyOverride(toml::table& doc, const SceneOverride& o) {
  const std::string where = "--set " + o.key + "=" + o.value;
  const std::vector<std::string> parts = Split(o.key);
  for (const std::string& p : parts) {
    if (p.empty()) throw InputError(where + ": empty segment in the key '" + o.key + "'");
  }
  // The value, parsed as TOML with this option as its source (messages then cite it).
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value, std::string_view(where));
  } catch (const toml::parse_error& e) {
    throw InputError(where + ": the value is not TOML (" + std::string(e.description()) +
                     "); strings need quotes, e.g. solver=\"cholmod\"");
  }
  toml::node* value = parsed.get("v");

  toml::table* table = &doc;
  std::string path;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    const std::string& seg = parts[k];
    path += (path.empty() ? "" : ".") + seg;
    toml::node* next = table->get(seg);
    if (next == nullptr) {
      table->insert(seg, toml::table{});
      table = table->get(seg)->as_table();
      continue;
    }
    if (toml::table* t = next->as_table()) {
      table = t;
      continue;
    }
    toml::array* array = next->as_array();
    if (array == nullptr || k + 2 >= parts.size()) {
      throw InputError(where + ": '" + path + "' is a value, not a table");
    }
    // An array of tables: the next segment is a name or an index.
    const std::string& pick = parts[++k];
    toml::table* chosen = nullptr;
    if (IsIndex(pick)) {
      const size_t i = std::stoul(pick);
      if (i < array->size()) chosen = (*array)[i].as_table();
    } else {
      for (toml::node& element : *array) {
        toml::table* t = element.as_table();
        if (t == nullptr) continue;
        const toml::node* name = t->get("name");
        if (name && name->value<std::string>() == pick) chosen = t;
      }
    }
    if (chosen == nullptr) {
      throw InputError(where + ": no entry '" + pick + "' in [[" + path + "]] (give its name or "
                       "its 0-based index)");
    }
    path += "." + pick;
    table = chosen;
  }
  table->insert_or_assign(parts.back(), std::move(*value));
}

}  // namespace shoal::engine
