#include "engine/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "engine/internal/toml_reader.h"
#include "engine/scene_validation.h"

namespace shoal::engine {
namespace {

using internal::FormatNumber;
using internal::Range;
using internal::TomlTable;

// ---- Allowed ranges (docs/scene-format.md lists the same) -----------------------------------
const Range kAnyNumber{};
const Range kPositive{0.0, 1e308, true, false};
const Range kNonNegative{0.0, 1e308};
const Range kCoordinate{-100.0, 100.0};          // [m] positions in any frame
const Range kLength{0.0, 100.0, true, false};    // [m] sizes, radii
const Range kAngle{-360.0, 360.0};               // [deg]
const Range kSpeed{-10.0, 10.0};                 // [m/s] per component
const Range kBodyConductivity{0.0, 1e8, true, false};  // [S/m]
const Range kCoefficient{-5.0, 5.0};             // k2, k3, k4
const Range kK1{-10.0, 10.0};
const Range kAlpha{-1.0, 4.0};
const Range kX0{-2.0, 2.0};
const Range kGainFactor{0.0, 10.0, true, false};
const Range kAmplifierGain{0.0, 1e6, true, false};
const Range kResistance{0.0, 1e9};
const Range kVoltageRange{0.0, 1000.0, true, false};
const Range kOffset{-10.0, 10.0};
const Range kNoise{0.0, 10.0};
const Range kFrequency{70.0, 450.0};
const Range kMirrorGain{-1e6, 1e6};

/// One settable parameter: its dotted path and allowed range/unit (for `set` events).
struct Settable {
  std::string_view path;
  Range range;
  std::string_view unit;
};
const Settable kDeviceSettables[] = {
    {"oscillator.alpha", kAlpha, ""},
    {"oscillator.k1", kK1, ""},
    {"oscillator.k1_negative", kK1, ""},
    {"oscillator.k2", kCoefficient, ""},
    {"oscillator.k3", kCoefficient, ""},
    {"oscillator.k4", kCoefficient, ""},
    {"clock.period", Range{1e-5, 10.0}, "s"},
    {"clock.frequency_offset", Range{-1e4, 1e4}, "Hz"},
    {"clock.drift", Range{-1e3, 1e3}, "Hz/s"},
    {"hardware.k_dac", kPositive, "codes"},
    {"hardware.amplifier_gain", kAmplifierGain, ""},
    {"hardware.gain_positive", kGainFactor, ""},
    {"hardware.gain_negative", kGainFactor, ""},
    {"hardware.noise_rms", kNoise, "V"},
    {"hardware.offset", kOffset, "V"},
    {"hardware.contact_resistance", kResistance, "Ohm"},
    {"mirror.gain", kMirrorGain, ""},
    {"mirror.delay", Range{0.0, 1000.0}, "ticks"},
    {"current.frequency", kFrequency, "Hz"},
    {"current.amplitude", Range{0.0, 10.0, true, false}, "V"},
};
const Settable kBodySettables[] = {
    {"conductivity", kBodyConductivity, "S/m"},
    {"buoyancy", Range{0.0, 10.0}, ""},
    {"drag_coefficient", Range{0.0, 10.0}, ""},
};
const Settable kTankSettables[] = {
    {"water_conductivity", Range{0.005, 5.0}, "S/m"},
};

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

bool ValidName(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// ---- [simulation], [tank], [field] ------------------------------------------------------------

void ReadSimulation(TomlTable& top, SimulationSpec& s) {
  auto t = top.Table("simulation", "simulation", &s.loc);
  if (!t) return;
  s.duration = t->Number("duration", s.duration, Range{0.0, 3600.0, true, false}, "s");
  s.dt = t->Number("dt", s.dt, Range{1e-5, 1.0}, "s");
  s.seed = static_cast<std::uint64_t>(
      t->Integer("seed", static_cast<long long>(s.seed), 0, std::numeric_limits<long long>::max()));
  t->RejectUnknownKeys();
  if (s.dt > s.duration)
    throw t->Error("dt", "dt = " + FormatNumber(s.dt) + " s is longer than duration = " +
                             FormatNumber(s.duration) + " s; lower dt or raise duration");
}

void ReadTank(TomlTable& top, TankSpec& s) {
  auto t = top.Table("tank", "tank", &s.loc);
  if (t) {
    s.size = t->Vec3("size", s.size, Range{0.01, 100.0}, "m");
    s.water_conductivity =
        t->Number("water_conductivity", s.water_conductivity, Range{0.005, 5.0}, "S/m");
    s.water_density = t->Number("water_density", s.water_density, Range{900.0, 1100.0}, "kg/m^3");
  }
  const Eigen::Vector3d ground_default(-0.5 * s.size.x(), 0.0, 0.0);
  s.ground_position = t ? t->Vec3("ground_position", ground_default, kCoordinate, "m")
                        : ground_default;
  if (t) t->RejectUnknownKeys();
}

void ReadField(TomlTable& top, const TankSpec& tank, FieldSpec& s) {
  auto t = top.Table("field", "field", &s.loc);
  s.water_depth = tank.size.z();
  if (!t) return;
  const long long dimension = t->Integer("dimension", s.dimension, 2, 3);
  s.dimension = static_cast<int>(dimension);
  s.cell_size = t->Number("cell_size", s.cell_size, Range{1e-4, 0.1}, "m");
  s.water_depth = t->Number("water_depth", tank.size.z(), kLength, "m");
  s.solver = t->Enum<FieldSolver>("solver", s.solver);
  s.tolerance = t->Number("tolerance", s.tolerance, Range{1e-14, 1e-3}, "");
  s.calibration = t->Enum<FieldCalibration>("calibration", s.calibration);
  s.resolve_distance = t->Number("resolve_distance", s.resolve_distance, Range{0.0, 1.0}, "m");
  s.resolve_every = static_cast<int>(t->Integer("resolve_every", s.resolve_every, 0, 1000000000));
  s.interpolate = t->Bool("interpolate", s.interpolate);
  s.coupling = t->Enum<CouplingModel>("coupling", s.coupling);
  s.reduction = t->Enum<PerDipoleReduction>("reduction", s.reduction);
  t->RejectUnknownKeys();

  if (t->Has("reduction") && s.coupling != CouplingModel::kPerDipole)
    throw t->Error("reduction", "reduction applies to coupling = \"per-dipole\" only (coupling "
                                "is \"" + std::string(ToString(s.coupling)) +
                                "\"); remove it or set coupling = \"per-dipole\"");

  if (s.water_depth > tank.size.z() * (1 + 1e-12))
    throw t->Error("water_depth", "water_depth = " + FormatNumber(s.water_depth) +
                                      " m is deeper than the tank (tank.size z = " +
                                      FormatNumber(tank.size.z()) + " m)");
  if (s.dimension == 3 && t->Has("water_depth"))
    throw t->Error("water_depth", "water_depth applies to 2D fields only; remove it or set "
                                  "dimension = 2 (a 3D field uses tank.size z)");
}

void CheckGridSize(const TankSpec& tank, const FieldSpec& s) {
  // At least 4 cells per axis; a grid bound keeps a typo from exhausting memory.
  const int axes = s.dimension;
  double cells = 1.0;
  for (int a = 0; a < axes; ++a) {
    const double n = std::floor(tank.size[a] / s.cell_size + 0.5);
    if (n < 4)
      throw InputError(s.loc.Of("cell_size"),
                       "field.cell_size = " + FormatNumber(s.cell_size) + " m gives " +
                           FormatNumber(n) + " cells along " + "xyz"[a] + " (tank " +
                           FormatNumber(tank.size[a]) + " m); need >= 4, lower cell_size");
    cells *= n;
  }
  constexpr double kMaxCells = 2e8;  // ~20 GB of CHOLMOD factor in 3D; far above any real use
  if (cells > kMaxCells)
    throw InputError(s.loc.Of("cell_size"),
                     "field.cell_size = " + FormatNumber(s.cell_size) + " m gives " +
                         FormatNumber(cells) + " cells (limit " + FormatNumber(kMaxCells) +
                         "); raise cell_size");
}

// ---- Shapes, motion, bodies ---------------------------------------------------------------

void ReadPrimitive(TomlTable& t, PrimitiveSpec& p, bool is_part) {
  if (!t.Has("kind"))
    throw t.TableError("missing required key 'kind' (\"sphere\", \"box\", \"capsule\", "
                       "\"cylinder\"" + std::string(is_part ? "" : " or \"compound\"") + ")");
  p.kind = t.Enum<ShapeType>("kind", ShapeType::kSphere);
  switch (p.kind) {
    case ShapeType::kSphere:
      p.radius = t.RequiredNumber("radius", kLength, "m");
      break;
    case ShapeType::kBox:
      if (!t.Has("size")) throw t.TableError("missing required key 'size' ([x, y, z] in m)");
      p.size = t.Vec3("size", p.size, kLength, "m");
      break;
    case ShapeType::kCapsule:
      p.radius = t.RequiredNumber("radius", kLength, "m");
      p.length = t.Number("length", 0.0, Range{0.0, 100.0}, "m");
      break;
    case ShapeType::kCylinder:
      p.radius = t.RequiredNumber("radius", kLength, "m");
      p.length = t.RequiredNumber("length", kLength, "m");
      break;
    case ShapeType::kCompound:
      throw t.Error("kind", "a compound's parts must be primitives (sphere, box, capsule, "
                            "cylinder)");
  }
  if (is_part) {
    p.offset_B = t.Vec3("offset", p.offset_B, kCoordinate, "m");
    p.orientation_deg = t.Vec3("orientation_deg", p.orientation_deg, kAngle, "deg");
  }
  t.RejectUnknownKeys();
}

void ReadShape(TomlTable& body, const std::string& path, ShapeSpec& shape) {
  auto t = body.Table("shape", path + ".shape", &shape.loc);
  if (!t)
    throw body.TableError("missing required key 'shape' (e.g. shape = { kind = \"capsule\", "
                          "radius = 0.03, length = 0.2 })");
  if (t->Has("kind") && t->String("kind", "") == "compound") {
    shape.kind = ShapeType::kCompound;
    const auto parts = t->TableArray("parts");
    if (parts.empty())
      throw t->TableError("a compound needs parts = [ { kind = ..., offset = [...] }, ... ]");
    for (size_t i = 0; i < parts.size(); ++i) {
      PrimitiveSpec part;
      TomlTable pt = t->Child(*parts[i], path + ".shape.parts[" + std::to_string(i) + "]",
                              &part.loc);
      ReadPrimitive(pt, part, /*is_part=*/true);
      shape.parts.push_back(part);
    }
    t->RejectUnknownKeys();
    return;
  }
  PrimitiveSpec p;
  ReadPrimitive(*t, p, /*is_part=*/false);
  p.loc = shape.loc;
  shape.kind = p.kind;
  shape.parts = {p};
}

void ReadMotion(TomlTable& body, const std::string& path, double duration, BodySpec& b) {
  MotionSpec& m = b.motion;
  auto t = body.Table("motion", path + ".motion", &m.loc);
  if (!t) return;
  m.kind = t->Enum<MotionType>("kind", m.kind);
  const bool kinematic_path = m.kind == MotionType::kWaypoints || m.kind == MotionType::kCircle;
  if (kinematic_path) m.orient = t->Enum<MotionOrient>("orient", m.orient);
  switch (m.kind) {
    case MotionType::kStatic: break;
    case MotionType::kWaypoints: {
      if (!t->Has("points") || !t->Has("times"))
        throw t->TableError("waypoints need points = [[x, y, z], ...] and times = [t1, ...]");
      m.points = t->Vec3List("points", kCoordinate, "m");
      m.times = t->NumberList("times", Range{0.0, 1e6, true, false}, "s");
      if (m.points.empty()) throw t->Error("points", "needs at least one point");
      if (m.points.size() != m.times.size())
        throw t->Error("times", "has " + std::to_string(m.times.size()) + " times for " +
                                    std::to_string(m.points.size()) +
                                    " points; give one time per point");
      for (size_t i = 1; i < m.times.size(); ++i)
        if (!(m.times[i] > m.times[i - 1]))
          throw t->Error("times", "times must increase strictly; times[" + std::to_string(i) +
                                      "] = " + FormatNumber(m.times[i]) + " s follows " +
                                      FormatNumber(m.times[i - 1]) + " s");
      break;
    }
    case MotionType::kConstantVelocity:
      if (!t->Has("velocity")) throw t->TableError("missing required key 'velocity' [m/s]");
      m.velocity = t->Vec3("velocity", m.velocity, kSpeed, "m/s");
      m.angular_velocity = t->Vec3("angular_velocity", m.angular_velocity, Range{-100, 100},
                                   "rad/s");
      break;
    case MotionType::kCircle: {
      if (!t->Has("center")) throw t->TableError("missing required key 'center' [x, y, z] in m");
      m.center = t->Vec3("center", m.center, kCoordinate, "m");
      m.radius = t->RequiredNumber("radius", kLength, "m");
      m.period = t->RequiredNumber("period", Range{0.0, 1e6, true, false}, "s");
      m.start_angle_deg = t->Number("start_angle_deg", m.start_angle_deg, kAngle, "deg");
      m.clockwise = t->Bool("clockwise", m.clockwise);
      const double th = m.start_angle_deg * 3.14159265358979323846 / 180.0;
      const Eigen::Vector3d start =
          m.center + m.radius * Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
      if (!body.Has("position")) {
        b.position = start;
      } else if ((b.position - start).norm() > 1e-9) {
        throw body.Error("position",
                         "the body starts on its circle at [" + FormatNumber(start.x()) + ", " +
                             FormatNumber(start.y()) + ", " + FormatNumber(start.z()) +
                             "] m (center + radius at start_angle_deg); set position to that "
                             "or remove it");
      }
      break;
    }
    case MotionType::kVelocitySetpoint:
      if (!t->Has("velocity")) throw t->TableError("missing required key 'velocity' [m/s]");
      m.velocity = t->Vec3("velocity", m.velocity, kSpeed, "m/s");
      m.gain = t->Number("gain", m.gain, Range{0.0, 1000.0, true, false}, "1/s");
      m.max_force = t->Number("max_force", m.max_force, Range{0.0, 1e6}, "N");
      break;
    case MotionType::kForce:
      m.force = t->Vec3("force", m.force, Range{-1e6, 1e6}, "N");
      m.torque = t->Vec3("torque", m.torque, Range{-1e6, 1e6}, "N m");
      m.force_in_body_frame = t->Bool("force_in_body_frame", m.force_in_body_frame);
      break;
  }
  const bool timed = m.kind != MotionType::kStatic && m.kind != MotionType::kWaypoints;
  const bool actuated = m.kind == MotionType::kVelocitySetpoint || m.kind == MotionType::kForce;
  if (timed) m.start_time = t->Number("start_time", m.start_time, Range{0.0, duration}, "s");
  if (actuated && t->Has("stop_time"))
    m.stop_time = t->Number("stop_time", duration, Range{m.start_time, 1e6, true, false}, "s");
  t->RejectUnknownKeys();
  const bool dynamic = m.kind == MotionType::kStatic || actuated;
  if (!dynamic && b.velocity != Eigen::Vector3d::Zero())
    throw body.Error("velocity", "a scripted (" + std::string(ToString(m.kind)) +
                                     ") body follows its path; remove the initial velocity");
}

BodySpec ReadBody(TomlTable& parent,
                  const toml::table& table,
                  BodyKind kind,
                  size_t index,
                  double duration) {
  BodySpec b;
  b.kind = kind;
  const std::string section = std::string(ToString(kind));
  TomlTable t = parent.Child(table, section + " #" + std::to_string(index + 1), &b.loc);
  b.name = t.RequiredString("name");
  if (!ValidName(b.name))
    throw t.Error("name", "name " + Quoted(b.name) +
                              " may use only letters, digits, '_', '-' and '.'");
  const std::string path = section + " " + Quoted(b.name);
  t = parent.Child(table, path, &b.loc);  // re-bind so messages name the body
  b.name = t.RequiredString("name");
  b.position = t.Vec3("position", b.position, kCoordinate, "m");
  b.orientation_deg = t.Vec3("orientation_deg", b.orientation_deg, kAngle, "deg");
  b.velocity = t.Vec3("velocity", b.velocity, kSpeed, "m/s");
  ReadShape(t, path, b.shape);
  const auto sigma = t.NumberOrWord("conductivity", "insulating", std::nullopt,
                                    kBodyConductivity, "S/m");
  b.insulating = !sigma.has_value();
  b.conductivity = sigma.value_or(0.0);
  b.mass = t.NumberOrAuto("mass", std::nullopt, Range{0.0, 1e6, true, false}, "kg");
  b.inertia = t.Vec3OrAuto("inertia", Range{0.0, 1e6, true, false}, "kg m^2");
  b.drag_coefficient = t.Number("drag_coefficient", b.drag_coefficient, Range{0, 10}, "");
  b.linear_damping = t.Number("linear_damping", b.linear_damping, Range{0, 1e6}, "N s/m");
  b.angular_damping = t.Number("angular_damping", b.angular_damping, Range{0, 1e6}, "N m s/rad");
  b.buoyancy = t.Number("buoyancy", b.buoyancy, Range{0, 10}, "");
  b.present = t.Bool("present", b.present);
  ReadMotion(t, path, duration, b);
  t.RejectUnknownKeys();
  return b;
}

// ---- Devices ------------------------------------------------------------------------------

std::optional<ElectrodePairSpec> ReadPair(TomlTable& dev,
                                          std::string_view key,
                                          const std::string& path) {
  ElectrodePairSpec pair;
  auto t = dev.Table(key, path + "." + std::string(key), &pair.loc);
  if (!t) return std::nullopt;
  if (!t->Has("plus") || !t->Has("minus"))
    throw t->TableError("an electrode pair needs plus = [x, y, z] and minus = [x, y, z] (m)");
  pair.plus = t->Vec3("plus", pair.plus, kCoordinate, "m");
  pair.minus = t->Vec3("minus", pair.minus, kCoordinate, "m");
  t->RejectUnknownKeys();
  return pair;
}

void ReadOscillator(TomlTable& dev,
                    const std::string& path,
                    bool emit,
                    bool receive,
                    OscillatorSpec& o) {
  const bool self_coupled = emit && receive;
  auto t = dev.Table("oscillator", path + ".oscillator", &o.loc);
  if (!t) {
    if (!self_coupled) o.k1 = 0.0;  // nothing to calibrate
    return;
  }
  o.alpha = t->Number("alpha", o.alpha, kAlpha, "");
  o.x0 = t->Number("x0", o.x0, kX0, "");
  o.k2 = t->Number("k2", o.k2, kCoefficient, "");
  o.k1 = t->NumberOrAuto("k1", std::nullopt, kK1, "");
  if (!self_coupled) {
    // Calibration needs the device's own emission at its own receiver.
    if (t->Has("k1") && !o.k1)
      throw t->Error("k1", "k1 = \"auto\" calibrates the self-signal, but the device does not " +
                               std::string(emit ? "receive" : "emit") + "; set k1 = 0 or remove it");
    if (!t->Has("k1")) o.k1 = 0.0;
  }
  if (t->Has("k1_negative")) {
    if (!o.k1)
      throw t->Error("k1_negative", "k1_negative needs a numeric k1 (k1 = \"auto\" calibrates "
                                    "both signs); set k1 or remove k1_negative");
    o.k1_negative = t->Number("k1_negative", 0.0, kK1, "");
  }
  o.k1_offset = t->Number("k1_offset", o.k1_offset, kK1, "");
  o.k3 = t->Number("k3", o.k3, kCoefficient, "");
  o.k4 = t->Number("k4", o.k4, kCoefficient, "");
  o.divergence_limit = t->Number("divergence_limit", o.divergence_limit, Range{1.0, 1e6}, "");
  t->RejectUnknownKeys();
}

void ReadCalibration(TomlTable& dev, const std::string& path, CalibrationSpec& c) {
  auto t = dev.Table("calibration", path + ".calibration", &c.loc);
  if (!t) return;
  c.strategy = t->Enum<CalibrationStrategy>("strategy", c.strategy);
  c.steps = static_cast<int>(t->Integer("steps", c.steps, 4, 100000));
  c.discard = static_cast<int>(t->Integer("discard", c.discard, 0, c.steps - 2));
  if (c.strategy == CalibrationStrategy::kWorkingRegion) {
    if (t->Has("working_region")) {
      const auto region = t->NumberList("working_region", Range{-10.0, 10.0}, "");
      if (region.size() != 2 || !(region[0] < 0.0 && region[1] > 0.0))
        throw t->Error("working_region",
                       "expected [min, max] with min < 0 < max (map units), e.g. [-0.2, 0.2]");
      c.working_region_min = region[0];
      c.working_region_max = region[1];
    }
  }
  if (c.strategy == CalibrationStrategy::kLookupTable)
    c.table_bins = static_cast<int>(t->Integer("table_bins", c.table_bins, 2, 4096));
  c.on_switch_on = t->Bool("on_switch_on", c.on_switch_on);
  t->RejectUnknownKeys();
}

void ReadClock(TomlTable& dev, const std::string& path, DeviceClockSpec& c) {
  auto t = dev.Table("clock", path + ".clock", &c.loc);
  if (!t) return;
  c.period = t->Number("period", c.period, Range{1e-5, 10.0}, "s");
  const double half_rate = 0.5 / c.period;
  c.frequency_offset = t->Number("frequency_offset", c.frequency_offset,
                                 Range{-half_rate, half_rate, true, true}, "Hz");
  c.drift = t->Number("drift", c.drift, Range{-1e3, 1e3}, "Hz/s");
  c.start_phase = t->Number("start_phase", c.start_phase, Range{0.0, 1.0, false, true}, "periods");
  c.jitter = t->Number("jitter", c.jitter, Range{0.0, c.period / 10.0}, "s");
  c.pulse_duration = t->Number("pulse_duration", c.period, Range{0.0, c.period, true, false}, "s");
  c.read_delay = t->Number("read_delay", std::min(c.read_delay, 0.5 * c.period),
                           Range{0.0, c.period, false, true}, "s");
  t->RejectUnknownKeys();
}

void ReadHardware(TomlTable& dev, const std::string& path, HardwareSpec& h) {
  auto t = dev.Table("hardware", path + ".hardware", &h.loc);
  if (!t) return;
  h.dac_bits = static_cast<int>(t->Integer("dac_bits", h.dac_bits, 4, 24));
  const double full = std::ldexp(1.0, h.dac_bits - 1);
  h.k_dac = t->NumberOrAuto("k_dac", std::nullopt, Range{0.0, full, true, true}, "codes");
  h.dac_voltage = t->Number("dac_voltage", h.dac_voltage, Range{0.0, 100.0, true, false}, "V");
  h.contact_resistance = t->Number("contact_resistance", h.contact_resistance, kResistance, "Ohm");
  h.amplifier_gain = t->Number("amplifier_gain", h.amplifier_gain, kAmplifierGain, "");
  h.gain_positive = t->Number("gain_positive", h.gain_positive, kGainFactor, "");
  h.gain_negative = t->Number("gain_negative", h.gain_negative, kGainFactor, "");
  h.input_range = t->Number("input_range", h.input_range, kVoltageRange, "V");
  h.highpass_cutoff = t->Number("highpass_cutoff", h.highpass_cutoff, Range{0.0, 1e5}, "Hz");
  h.noise_rms = t->Number("noise_rms", h.noise_rms, kNoise, "V");
  h.offset = t->Number("offset", h.offset, kOffset, "V");
  h.adc_bits = static_cast<int>(t->Integer("adc_bits", h.adc_bits, 0, 24));
  h.adc_range = t->Number("adc_range", h.adc_range, kVoltageRange, "V");
  h.receive_scale = t->NumberOrAuto("receive_scale", std::nullopt, Range{0.0, 1e9, true, false},
                                    "V");
  t->RejectUnknownKeys();
}

void ReadMirror(TomlTable& dev, const std::string& path, MirrorSpec& m) {
  auto t = dev.Table("mirror", path + ".mirror", &m.loc);
  if (!t) return;
  m.delay = static_cast<int>(t->Integer("delay", m.delay, 0, 1000));
  m.gain = t->NumberOrAuto("gain", std::nullopt, kMirrorGain, "");
  m.off_while_reading = t->Bool("off_while_reading", m.off_while_reading);
  t->RejectUnknownKeys();
}

void ReadCurrent(TomlTable& dev, const std::string& path, CurrentModeSpec& c) {
  auto t = dev.Table("current", path + ".current", &c.loc);
  if (!t) return;
  c.frequency = t->Number("frequency", c.frequency, kFrequency, "Hz");
  c.amplitude = t->Number("amplitude", c.amplitude, Range{0.0, 10.0, true, false}, "V");
  c.phase_deg = t->Number("phase_deg", c.phase_deg, kAngle, "deg");
  c.rms_window = t->Number("rms_window", std::max(c.rms_window, 2.0 / c.frequency),
                           Range{2.0 / c.frequency, 1000.0}, "s");
  c.sample_rate = t->Number("sample_rate", std::max(c.sample_rate, 10.0 * c.frequency),
                            Range{10.0 * c.frequency, 1e6}, "Hz");
  t->RejectUnknownKeys();
}

DeviceSpec ReadDevice(TomlTable& parent, const toml::table& table, size_t index) {
  DeviceSpec d;
  TomlTable first = parent.Child(table, "device #" + std::to_string(index + 1), &d.loc);
  d.name = first.RequiredString("name");
  if (!ValidName(d.name))
    throw first.Error("name", "name " + Quoted(d.name) +
                                  " may use only letters, digits, '_', '-' and '.'");
  const std::string path = "device " + Quoted(d.name);
  TomlTable t = parent.Child(table, path, &d.loc);
  d.name = t.RequiredString("name");
  d.body = t.String("body", "");
  // A body-less device may give a holder frame; its electrodes are folded into the world
  // frame below.
  Eigen::Vector3d holder_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d holder_orientation_deg = Eigen::Vector3d::Zero();
  if (d.body.empty()) {
    holder_position = t.Vec3("position", holder_position, kCoordinate, "m");
    holder_orientation_deg = t.Vec3("orientation_deg", holder_orientation_deg, kAngle, "deg");
  } else {
    for (std::string_view key : {"position", "orientation_deg"})
      if (t.Has(key))
        throw t.Error(key, "a device on body " + Quoted(d.body) + " uses the body's frame; "
                           "place the body instead, or remove 'body' for a fixed holder");
  }
  d.mode = t.Enum<DeviceMode>("mode", d.mode);
  d.role = t.Enum<DeviceRole>("role", d.role);
  d.emit = t.Bool("emit", d.emit);
  d.receive = t.Bool("receive", d.receive);
  d.enabled = t.Bool("enabled", d.enabled);
  d.emitter = ReadPair(t, "emitter", path);
  d.receiver = ReadPair(t, "receiver", path);
  d.electrode_radius = t.Number("electrode_radius", d.electrode_radius, Range{1e-5, 0.05}, "m");
  if (d.body.empty()) {
    const Eigen::Matrix3d R_WH = BodyRotation(holder_orientation_deg);
    for (auto* pair : {&d.emitter, &d.receiver}) {
      if (!*pair) continue;
      (*pair)->plus = holder_position + R_WH * (*pair)->plus;
      (*pair)->minus = holder_position + R_WH * (*pair)->minus;
    }
  }

  const bool current = d.mode == DeviceMode::kCurrent;
  const bool mirror = d.role == DeviceRole::kMirror;
  if (current) {
    // A current-mode pair always drives and senses; it runs no map.
    for (std::string_view key : {"emit", "receive"})
      if (t.Has(key))
        throw t.Error(key, "a current-mode device always drives and senses its pair; remove '" +
                               std::string(key) + "'");
    if (mirror) throw t.Error("role", "role = \"mirror\" needs mode = \"potential\"");
    if (d.receiver)
      throw t.Error("receiver", "a current-mode device senses through its emitter pair; "
                                "remove [receiver]");
    for (std::string_view key : {"oscillator", "calibration", "mirror"})
      if (t.Has(key))
        throw t.Error(key, "a current-mode device runs no map; remove [" + path + "." +
                               std::string(key) + "] or set mode = \"potential\"");
    if (!d.emitter)
      throw t.TableError("a current-mode device needs its electrode pair: emitter = { plus = "
                         "[x, y, z], minus = [x, y, z] }");
    ReadCurrent(t, path, d.current);
  } else {
    if (t.Has("current"))
      throw t.Error("current", "[current] applies to mode = \"current\" only");
    if (mirror) {
      if (t.Has("oscillator"))
        throw t.Error("oscillator", "a mirror runs no map; remove [" + path + ".oscillator]");
      if (!d.emit || !d.receive)
        throw t.Error(d.emit ? "receive" : "emit",
                      "a mirror both senses and re-emits; remove emit/receive = false");
      ReadMirror(t, path, d.mirror);
    } else {
      if (t.Has("mirror"))
        throw t.Error("mirror", "[mirror] needs role = \"mirror\"");
      ReadOscillator(t, path, d.emit, d.receive, d.oscillator);
    }
    if (!d.emit && !d.receive)
      throw t.Error("receive", "the device neither emits nor receives; set emit or receive to "
                               "true, or remove the device");
    if (d.emit && !d.emitter)
      throw t.TableError("the device emits but has no emitter: add emitter = { plus = [x, y, "
                         "z], minus = [x, y, z] } (m, body frame) or set emit = false");
    if (!d.emit && d.emitter)
      throw t.Error("emitter", "emit = false, so the emitter is never driven; remove it or set "
                               "emit = true");
    if (d.receive && !d.receiver)
      throw t.TableError("the device receives but has no receiver: add receiver = { plus = "
                         "[x, y, z], minus = [x, y, z] } (m, body frame) or set receive = false");
    if (!d.receive && d.receiver)
      throw t.Error("receiver", "receive = false, so the receiver is never read; remove it or "
                                "set receive = true");
    const bool calibrates = (!mirror && !d.oscillator.k1.has_value()) ||
                            (mirror && !d.mirror.gain.has_value());
    if (t.Has("calibration") && !calibrates)
      throw t.Error("calibration",
                    mirror ? "mirror.gain is set, so nothing is calibrated; remove [calibration] "
                             "or set mirror.gain = \"auto\""
                           : "oscillator.k1 is set, so nothing is calibrated; remove "
                             "[calibration] or set oscillator.k1 = \"auto\"");
    ReadCalibration(t, path, d.calibration);
  }
  ReadClock(t, path, d.clock);
  if (!d.clock.pulse_duration) d.clock.pulse_duration = d.clock.period;
  ReadHardware(t, path, d.hardware);
  t.RejectUnknownKeys();
  return d;
}

// ---- Events -------------------------------------------------------------------------------

EventSpec ReadEvent(TomlTable& parent,
                    const toml::table& table,
                    size_t index,
                    const SceneSpec& scene) {
  EventSpec e;
  TomlTable t = parent.Child(table, "event #" + std::to_string(index + 1), &e.loc);
  e.time = t.RequiredNumber("time", Range{0.0, scene.simulation.duration}, "s");
  if (!t.Has("action"))
    throw t.TableError("missing required key 'action' (device_on, device_off, mirror_on, "
                       "mirror_off, set, insert_body, remove_body)");
  e.action = t.Enum<EventAction>("action", e.action);
  e.target = t.RequiredString("target");

  const int device = scene.FindDevice(e.target);
  const int body = scene.FindBody(e.target);
  auto names = [&](bool devices, bool bodies) {
    std::vector<std::string> n;
    if (devices)
      for (const auto& d : scene.devices) n.push_back(d.name);
    if (bodies)
      for (const auto& b : scene.bodies) n.push_back(b.name);
    return n;
  };
  auto unknown_target = [&](std::string_view what, const std::vector<std::string>& candidates) {
    std::string message = "no " + std::string(what) + " named " + Quoted(e.target);
    if (std::string best = internal::ClosestMatch(e.target, candidates); !best.empty())
      message += "; did you mean " + Quoted(best) + "?";
    return t.Error("target", message);
  };

  switch (e.action) {
    case EventAction::kDeviceOn:
    case EventAction::kDeviceOff:
      if (device < 0) throw unknown_target("device", names(true, false));
      break;
    case EventAction::kMirrorOn:
    case EventAction::kMirrorOff:
      if (device < 0) throw unknown_target("device", names(true, false));
      if (scene.devices[device].role != DeviceRole::kMirror)
        throw t.Error("action", "device " + Quoted(e.target) +
                                    " is not a mirror (role = \"mirror\"); use device_on/off");
      break;
    case EventAction::kInsertBody:
      if (body < 0) throw unknown_target("body", names(false, true));
      e.position = t.OptionalVec3("position", kCoordinate, "m");
      e.orientation_deg = t.OptionalVec3("orientation_deg", kAngle, "deg");
      break;
    case EventAction::kRemoveBody:
      if (body < 0) throw unknown_target("body", names(false, true));
      break;
    case EventAction::kSet: {
      e.parameter = t.RequiredString("parameter");
      std::vector<Settable> allowed;
      if (e.target == "tank") {
        allowed.assign(std::begin(kTankSettables), std::end(kTankSettables));
      } else if (device >= 0) {
        allowed.assign(std::begin(kDeviceSettables), std::end(kDeviceSettables));
      } else if (body >= 0) {
        allowed.assign(std::begin(kBodySettables), std::end(kBodySettables));
      } else {
        auto candidates = names(true, true);
        candidates.push_back("tank");
        throw unknown_target("device, body or \"tank\"", candidates);
      }
      const Settable* match = nullptr;
      std::vector<std::string> paths;
      for (const Settable& s : allowed) {
        paths.emplace_back(s.path);
        if (s.path == e.parameter) match = &s;
      }
      if (match == nullptr) {
        std::string message = "cannot set " + Quoted(e.parameter) + " on " + Quoted(e.target);
        if (std::string best = internal::ClosestMatch(e.parameter, paths); !best.empty())
          message += "; did you mean " + Quoted(best) + "?";
        std::string list;
        for (const auto& p : paths) list += (list.empty() ? "" : ", ") + p;
        throw t.Error("parameter", message + " Settable: " + list + ".");
      }
      e.value = t.RequiredNumber("value", match->range, match->unit);
      break;
    }
  }
  t.RejectUnknownKeys();
  return e;
}

// Bodies enter and leave the water consistently: insert only what is out, remove only what is in.
void CheckEventSequence(const SceneSpec& scene) {
  std::vector<bool> present;
  for (const auto& b : scene.bodies) present.push_back(b.present);
  for (const EventSpec& e : scene.events) {
    if (e.action != EventAction::kInsertBody && e.action != EventAction::kRemoveBody) continue;
    const int i = scene.FindBody(e.target);
    const bool insert = e.action == EventAction::kInsertBody;
    if (present[i] == insert)
      throw InputError(e.loc.Of("action"),
                       "body " + Quoted(e.target) + " is already " +
                           (insert ? "in" : "out of") + " the water at t = " +
                           FormatNumber(e.time) + " s" +
                           (insert ? "; give it present = false to insert it later" : ""));
    present[i] = insert;
  }
}

// ---- [output] ----------------------------------------------------------------------------

void ReadOutput(TomlTable& top, SceneSpec& scene) {
  OutputSpec& o = scene.output;
  auto t = top.Table("output", "output", &o.loc);
  if (!t) return;
  o.traces = t->Bool("traces", o.traces);
  o.trace_every = static_cast<int>(t->Integer("trace_every", o.trace_every, 1, 1000000000));
  o.summary = t->Bool("summary", o.summary);
  o.couplings = t->Bool("couplings", o.couplings);
  o.bodies = t->Bool("bodies", o.bodies);
  o.fields = t->Bool("fields", o.fields);
  const double duration = scene.simulation.duration;

  const auto maps = t->TableArray("field_map");
  for (size_t i = 0; i < maps.size(); ++i) {
    FieldMapSpec f;
    TomlTable m = t->Child(*maps[i], "output.field_map #" + std::to_string(i + 1), &f.loc);
    if (!m.Has("times")) throw m.TableError("missing required key 'times' = [t1, ...] (s)");
    f.times = m.NumberList("times", Range{0.0, duration}, "s");
    if (f.times.empty()) throw m.Error("times", "needs at least one time");
    f.quantity = m.Enum<FieldQuantity>("quantity", f.quantity);
    f.device = m.String("device", "");
    if (!f.device.empty()) {
      const int d = scene.FindDevice(f.device);
      if (d < 0) throw m.Error("device", "no device named " + Quoted(f.device));
      if (!scene.devices[d].emitter)
        throw m.Error("device", "device " + Quoted(f.device) + " has no emitter to show");
    }
    if (scene.field.dimension == 3) {
      const std::string axis = m.String("slice_axis", "z");
      if (axis != "x" && axis != "y" && axis != "z")
        throw m.Error("slice_axis", "expected \"x\", \"y\" or \"z\", got \"" + axis + "\"");
      f.slice_axis = axis[0];
      const int a = f.slice_axis - 'x';
      const double half = 0.5 * scene.tank.size[a];
      f.slice_position = m.Number("slice_position", 0.0, Range{-half, half}, "m");
    } else {
      for (std::string_view key : {"slice_axis", "slice_position"})
        if (m.Has(key))
          throw m.Error(key, "a 2D field is its own slice; remove '" + std::string(key) + "'");
    }
    f.width = static_cast<int>(m.Integer("width", f.width, 64, 8192));
    f.isolines = m.Bool("isolines", f.isolines);
    // An explicit colour range: both ends or neither ("auto": one range fitted over the run's
    // maps of the same quantity).
    const Range any{-1e30, 1e30};
    f.vmin = m.NumberOrAuto("vmin", std::nullopt, any, "(quantity unit)");
    f.vmax = m.NumberOrAuto("vmax", std::nullopt, any, "(quantity unit)");
    if (f.vmin.has_value() != f.vmax.has_value()) {
      throw m.Error(f.vmin ? "vmin" : "vmax", "give both vmin and vmax, or neither");
    }
    if (f.vmin && !(*f.vmin < *f.vmax)) throw m.Error("vmax", "must be greater than vmin");
    m.RejectUnknownKeys();
    o.field_maps.push_back(f);
  }

  const auto plots = t->TableArray("plot");
  std::set<std::string> plot_names;
  for (size_t i = 0; i < plots.size(); ++i) {
    PlotSpec p;
    TomlTable m = t->Child(*plots[i], "output.plot #" + std::to_string(i + 1), &p.loc);
    p.name = m.RequiredString("name");
    if (!ValidName(p.name))
      throw m.Error("name", "plot name " + Quoted(p.name) +
                                " may use only letters, digits, '_', '-' and '.'");
    if (!plot_names.insert(p.name).second)
      throw m.Error("name", "a plot named " + Quoted(p.name) + " exists already");
    p.quantity = m.Enum<TraceQuantity>("quantity", p.quantity);
    p.devices = m.StringList("devices");
    std::vector<std::string> all;
    for (const auto& d : scene.devices) all.push_back(d.name);
    for (const std::string& name : p.devices) {
      if (scene.FindDevice(name) < 0) {
        std::string message = "no device named " + Quoted(name);
        if (std::string best = internal::ClosestMatch(name, all); !best.empty())
          message += "; did you mean " + Quoted(best) + "?";
        throw m.Error("devices", message);
      }
    }
    const std::vector<std::string>& shown = p.devices.empty() ? all : p.devices;
    const bool impedance = p.quantity == TraceQuantity::kImpedance;
    for (const std::string& name : shown) {
      const bool current = scene.devices[scene.FindDevice(name)].mode == DeviceMode::kCurrent;
      if (impedance != current && !p.devices.empty())
        throw m.Error("quantity", std::string(ToString(p.quantity)) + " is not recorded for " +
                                      (current ? "current" : "potential") + "-mode device " +
                                      Quoted(name));
    }
    p.offsets = m.NumberList("offsets", kAnyNumber, "");
    if (!p.offsets.empty() && p.offsets.size() != shown.size())
      throw m.Error("offsets", "has " + std::to_string(p.offsets.size()) + " offsets for " +
                                   std::to_string(shown.size()) + " devices; give one per device");
    p.from = m.Number("from", p.from, Range{0.0, duration, false, true}, "s");
    if (m.Has("to")) p.to = m.Number("to", duration, Range{p.from, duration, true, false}, "s");
    m.RejectUnknownKeys();
    o.plots.push_back(p);
  }
  t->RejectUnknownKeys();
}

// ---- Cross references ---------------------------------------------------------------------

void CheckNamesAndReferences(const SceneSpec& scene) {
  std::map<std::string, const KeyLocations*> seen;
  auto claim = [&](const std::string& name, const KeyLocations& loc, std::string_view what) {
    if (name == "tank")
      throw InputError(loc.Of("name"), std::string(what) + " name 'tank' is reserved (set "
                                       "events use it for the tank)");
    auto [it, fresh] = seen.emplace(name, &loc);
    if (!fresh)
      throw InputError(loc.Of("name"), std::string(what) + " name " + Quoted(name) +
                                           " is already used at " +
                                           it->second->Of("name").ToString() +
                                           "; names are unique over bodies and devices");
  };
  for (const auto& b : scene.bodies) claim(b.name, b.loc, ToString(b.kind));
  for (const auto& d : scene.devices) claim(d.name, d.loc, "device");

  for (const auto& d : scene.devices) {
    if (d.body.empty()) continue;
    const int b = scene.FindBody(d.body);
    if (b < 0) {
      std::vector<std::string> auvs;
      for (const auto& body : scene.bodies)
        if (body.kind == BodyKind::kAuv) auvs.push_back(body.name);
      std::string message = "device " + Quoted(d.name) + ": no auv named " + Quoted(d.body);
      if (std::string best = internal::ClosestMatch(d.body, auvs); !best.empty())
        message += "; did you mean " + Quoted(best) + "?";
      throw InputError(d.loc.Of("body"), message);
    }
    if (scene.bodies[b].kind != BodyKind::kAuv)
      throw InputError(d.loc.Of("body"), "device " + Quoted(d.name) + ": body " +
                                             Quoted(d.body) + " is an obstacle; devices "
                                             "ride on [[auv]] bodies");
  }
}

}  // namespace

SceneSpec ParseScene(std::string_view text,
                     const std::string& source_name,
                     const SceneLoadOptions& options) {
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    SourceLocation where;
    where.file = source_name;
    where.line = static_cast<int>(e.source().begin.line);
    where.column = static_cast<int>(e.source().begin.column);
    throw InputError(where, "TOML syntax error: " + std::string(e.description()));
  }
  for (const SceneOverride& o : options.overrides) ApplyOverride(doc, o);
  auto file = std::make_shared<const std::string>(source_name);

  SceneSpec spec;
  spec.source = source_name;
  TomlTable top(doc, file, "", &spec.loc);
  spec.loc.table.line = 1;
  spec.loc.table.column = 1;
  // Unknown top-level sections (a typo like [simulaton], or the reserved [sweep]) first, so
  // that no section is silently defaulted.
  for (std::string_view key : {"title", "description", "simulation", "tank", "field", "auv",
                               "obstacle", "device", "event", "output"})
    top.Has(key);
  top.RejectUnknownKeys();

  spec.title = top.String("title", "");
  spec.description = top.String("description", "");
  ReadSimulation(top, spec.simulation);
  ReadTank(top, spec.tank);
  ReadField(top, spec.tank, spec.field);
  CheckGridSize(spec.tank, spec.field);

  const auto auvs = top.TableArray("auv");
  for (size_t i = 0; i < auvs.size(); ++i)
    spec.bodies.push_back(ReadBody(top, *auvs[i], BodyKind::kAuv, i, spec.simulation.duration));
  const auto obstacles = top.TableArray("obstacle");
  for (size_t i = 0; i < obstacles.size(); ++i)
    spec.bodies.push_back(ReadBody(top, *obstacles[i], BodyKind::kObstacle, i, spec.simulation.duration));
  const auto devices = top.TableArray("device");
  for (size_t i = 0; i < devices.size(); ++i)
    spec.devices.push_back(ReadDevice(top, *devices[i], i));
  CheckNamesAndReferences(spec);

  const auto events = top.TableArray("event");
  for (size_t i = 0; i < events.size(); ++i)
    spec.events.push_back(ReadEvent(top, *events[i], i, spec));
  std::stable_sort(spec.events.begin(), spec.events.end(),
                   [](const EventSpec& a, const EventSpec& b) { return a.time < b.time; });
  CheckEventSequence(spec);

  ReadOutput(top, spec);
  top.RejectUnknownKeys();

  if (options.validate_geometry) ValidateSceneGeometry(spec);
  return spec;
}

SceneSpec LoadScene(const std::string& path, const SceneLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScene(text.str(), path, options);
}

}  // namespace shoal::engine
