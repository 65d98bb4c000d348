#include "engine/saved_snapshot.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"

namespace shoal::engine {
namespace {

using json = nlohmann::ordered_json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d ToVec(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

}  // namespace

std::string SavedSnapshotJson(const FieldSnapshot& s) {
  json j;
  j["time"] = s.time;
  j["reason"] = s.reason;
  j["full_scale_drive"] = s.full_scale_drive;
  json shapes = json::array();
  if (s.shapes) {
    for (const field::Shape& sh : *s.shapes) {
      json r = json::array();
      for (int a = 0; a < 3; ++a) r.push_back(Vec(sh.R_WB.row(a).transpose()));
      shapes.push_back({{"name", sh.name},
                        {"kind", field::ToString(sh.kind)},
                        {"p_W", Vec(sh.p_W)},
                        {"R_WB", r},
                        {"radius", sh.radius},
                        {"half_extents", Vec(sh.half_extents)},
                        {"half_length", sh.half_length},
                        {"conductivity", sh.conductivity}});
    }
  }
  j["shapes"] = shapes;
  json electrodes = json::array();
  for (const ElectrodeMarker& e : s.electrodes) {
    electrodes.push_back({{"device", e.device},
                          {"role", e.role},
                          {"plus_W", Vec(e.plus_W)},
                          {"minus_W", Vec(e.minus_W)}});
  }
  j["electrodes"] = electrodes;
  json units = json::array();
  for (const auto& [name, f] : s.unit_fields) {
    (void)f;
    units.push_back(name);
  }
  j["unit_devices"] = units;
  return j.dump(2) + "\n";
}

SavedSnapshot ReadSavedSnapshot(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read the saved field's description");
  SavedSnapshot s;
  try {
    const json j = json::parse(in);
    s.time = j.at("time").get<double>();
    s.reason = j.at("reason").get<std::string>();
    s.full_scale_drive = j.at("full_scale_drive").get<bool>();
    for (const json& sh : j.at("shapes")) {
      field::Shape shape;
      shape.name = sh.at("name").get<std::string>();
      shape.kind = field::ParseShapeKind(sh.at("kind").get<std::string>());
      shape.p_W = ToVec(sh.at("p_W"));
      for (int a = 0; a < 3; ++a) shape.R_WB.row(a) = ToVec(sh.at("R_WB").at(a)).transpose();
      shape.radius = sh.at("radius").get<double>();
      shape.half_extents = ToVec(sh.at("half_extents"));
      shape.half_length = sh.at("half_length").get<double>();
      shape.conductivity = sh.at("conductivity").get<double>();
      s.shapes.push_back(shape);
    }
    for (const json& e : j.at("electrodes")) {
      s.electrodes.push_back({e.at("device").get<std::string>(), e.at("role").get<std::string>(),
                              ToVec(e.at("plus_W")), ToVec(e.at("minus_W"))});
    }
    for (const json& u : j.at("unit_devices")) s.unit_devices.push_back(u.get<std::string>());
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not a saved field description: " + e.what());
  }
  return s;
}

}  // namespace shoal::engine
