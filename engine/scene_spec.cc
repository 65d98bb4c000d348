#include "engine/scene_spec.h"

#include <array>
#include <utility>

namespace shoal::engine {
namespace {

// One table per enum: enumerator <-> scene-file name, in declaration order.
template <class E>
struct NameTable;

#define SHOAL_NAME_TABLE(E, ...)                                              \
  template <>                                                                 \
  struct NameTable<E> {                                                       \
    static constexpr std::pair<E, std::string_view> kEntries[] = {__VA_ARGS__}; \
  };

SHOAL_NAME_TABLE(FieldSolver, {FieldSolver::kAuto, "auto"}, {FieldSolver::kCholmod, "cholmod"},
                 {FieldSolver::kPfmg, "pfmg"}, {FieldSolver::kMultigrid, "multigrid"})
SHOAL_NAME_TABLE(FieldCalibration, {FieldCalibration::kNone, "none"},
                 {FieldCalibration::kHomogeneousTank, "homogeneous-tank"})
SHOAL_NAME_TABLE(CouplingModel, {CouplingModel::kHardware, "hardware"},
                 {CouplingModel::kMatrix, "matrix"}, {CouplingModel::kPerDipole, "per-dipole"})
SHOAL_NAME_TABLE(PerDipoleReduction, {PerDipoleReduction::kMeanOverReceivers, "mean"},
                 {PerDipoleReduction::kMaxOverReceivers, "max"})
SHOAL_NAME_TABLE(ShapeType, {ShapeType::kSphere, "sphere"}, {ShapeType::kBox, "box"},
                 {ShapeType::kCapsule, "capsule"}, {ShapeType::kCylinder, "cylinder"},
                 {ShapeType::kCompound, "compound"})
SHOAL_NAME_TABLE(MotionType, {MotionType::kStatic, "static"},
                 {MotionType::kWaypoints, "waypoints"},
                 {MotionType::kConstantVelocity, "constant_velocity"},
                 {MotionType::kCircle, "circle"},
                 {MotionType::kVelocitySetpoint, "velocity_setpoint"},
                 {MotionType::kForce, "force"})
SHOAL_NAME_TABLE(MotionOrient, {MotionOrient::kFixed, "fixed"}, {MotionOrient::kPath, "path"})
SHOAL_NAME_TABLE(BodyKind, {BodyKind::kAuv, "auv"}, {BodyKind::kObstacle, "obstacle"})
SHOAL_NAME_TABLE(DeviceMode, {DeviceMode::kPotential, "potential"},
                 {DeviceMode::kCurrent, "current"})
SHOAL_NAME_TABLE(DeviceRole, {DeviceRole::kOscillator, "oscillator"},
                 {DeviceRole::kMirror, "mirror"})
SHOAL_NAME_TABLE(CalibrationStrategy, {CalibrationStrategy::kSingle, "single"},
                 {CalibrationStrategy::kSign, "sign"},
                 {CalibrationStrategy::kWorkingRegion, "working_region"},
                 {CalibrationStrategy::kLookupTable, "lookup_table"})
SHOAL_NAME_TABLE(EventAction, {EventAction::kDeviceOn, "device_on"},
                 {EventAction::kDeviceOff, "device_off"}, {EventAction::kMirrorOn, "mirror_on"},
                 {EventAction::kMirrorOff, "mirror_off"}, {EventAction::kSet, "set"},
                 {EventAction::kInsertBody, "insert_body"},
                 {EventAction::kRemoveBody, "remove_body"})
SHOAL_NAME_TABLE(FieldQuantity, {FieldQuantity::kPotential, "potential"},
                 {FieldQuantity::kFieldMagnitude, "field_magnitude"},
                 {FieldQuantity::kCurrentDensity, "current_density"})
SHOAL_NAME_TABLE(TraceQuantity, {TraceQuantity::kX, "x"}, {TraceQuantity::kEmitted, "emitted"},
                 {TraceQuantity::kReceived, "received"},
                 {TraceQuantity::kCompensated, "compensated"},
                 {TraceQuantity::kImpedance, "impedance"}, {TraceQuantity::kRatio, "ratio"})
#undef SHOAL_NAME_TABLE

template <class E>
std::string_view NameOf(E v) {
  for (const auto& [e, name] : NameTable<E>::kEntries)
    if (e == v) return name;
  SHOAL_CHECK(false) << "enumerator " << static_cast<int>(v) << " has no scene-file name";
  return {};
}

}  // namespace

template <class E>
std::optional<E> ParseEnum(std::string_view name) {
  for (const auto& [e, n] : NameTable<E>::kEntries)
    if (n == name) return e;
  return std::nullopt;
}

template <class E>
std::vector<std::string_view> EnumNames() {
  std::vector<std::string_view> names;
  for (const auto& entry : NameTable<E>::kEntries) names.push_back(entry.second);
  return names;
}

#define SHOAL_ENUM_API(E)                                               \
  std::string_view ToString(E v) { return NameOf(v); }                  \
  template std::optional<E> ParseEnum<E>(std::string_view name);        \
  template std::vector<std::string_view> EnumNames<E>();

SHOAL_ENUM_API(FieldSolver)
SHOAL_ENUM_API(FieldCalibration)
SHOAL_ENUM_API(CouplingModel)
SHOAL_ENUM_API(PerDipoleReduction)
SHOAL_ENUM_API(ShapeType)
SHOAL_ENUM_API(MotionType)
SHOAL_ENUM_API(MotionOrient)
SHOAL_ENUM_API(BodyKind)
SHOAL_ENUM_API(DeviceMode)
SHOAL_ENUM_API(DeviceRole)
SHOAL_ENUM_API(CalibrationStrategy)
SHOAL_ENUM_API(EventAction)
SHOAL_ENUM_API(FieldQuantity)
SHOAL_ENUM_API(TraceQuantity)
#undef SHOAL_ENUM_API

}  // namespace shoal::engine
