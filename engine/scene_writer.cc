#include "engine/scene_writer.h"

#include <sstream>

#include <fmt/format.h>

#include "common/version.h"

namespace shoal::engine {
namespace {

// A TOML float that reads back to exactly v ("1.0", "0.1", "1e-05").
std::string Num(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "n": inf / nan never occur
  return s;
}

std::string Str(const std::string& v) {
  std::string s = "\"";
  for (char c : v) {
    switch (c) {
      case '"': s += "\\\""; break;
      case '\\': s += "\\\\"; break;
      case '\n': s += "\\n"; break;
      case '\t': s += "\\t"; break;
      case '\r': s += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          s += fmt::format("\\u{:04X}", static_cast<int>(c));
        else
          s += c;
    }
  }
  return s + "\"";
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

std::string Bool(bool b) { return b ? "true" : "false"; }

std::string Auto(const std::optional<double>& v) { return v ? Num(*v) : "\"auto\""; }

template <class T>
std::string List(const std::vector<T>& values, std::string (*format)(const T&)) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + format(values[i]);
  return s + "]";
}
std::string NumRef(const double& v) { return Num(v); }
std::string StrRef(const std::string& v) { return Str(v); }
std::string VecRef(const Eigen::Vector3d& v) { return Vec(v); }

std::string Primitive(const PrimitiveSpec& p, bool is_part) {
  std::string s = "{ kind = " + Str(std::string(ToString(p.kind)));
  switch (p.kind) {
    case ShapeType::kSphere: s += ", radius = " + Num(p.radius); break;
    case ShapeType::kBox: s += ", size = " + Vec(p.size); break;
    case ShapeType::kCapsule:
    case ShapeType::kCylinder:
      s += ", radius = " + Num(p.radius) + ", length = " + Num(p.length);
      break;
    case ShapeType::kCompound: break;
  }
  if (is_part)
    s += ", offset = " + Vec(p.offset_B) + ", orientation_deg = " + Vec(p.orientation_deg);
  return s + " }";
}

std::string Shape(const ShapeSpec& shape) {
  if (shape.kind != ShapeType::kCompound) return Primitive(shape.parts.front(), false);
  std::string s = "{ kind = \"compound\", parts = [\n";
  for (const PrimitiveSpec& p : shape.parts) s += "    " + Primitive(p, true) + ",\n";
  return s + "] }";
}

void WriteMotion(std::ostream& o, const std::string& section, const MotionSpec& m) {
  o << "\n[" << section << ".motion]\n";
  o << "kind = " << Str(std::string(ToString(m.kind))) << "\n";
  switch (m.kind) {
    case MotionType::kStatic: break;
    case MotionType::kWaypoints:
      o << "orient = " << Str(std::string(ToString(m.orient))) << "\n";
      o << "points = " << List(m.points, VecRef) << "\n";
      o << "times = " << List(m.times, NumRef) << "\n";
      break;
    case MotionType::kConstantVelocity:
      o << "velocity = " << Vec(m.velocity) << "\n";
      o << "angular_velocity = " << Vec(m.angular_velocity) << "\n";
      break;
    case MotionType::kCircle:
      o << "orient = " << Str(std::string(ToString(m.orient))) << "\n";
      o << "center = " << Vec(m.center) << "\nradius = " << Num(m.radius)
        << "\nperiod = " << Num(m.period) << "\nstart_angle_deg = " << Num(m.start_angle_deg)
        << "\nclockwise = " << Bool(m.clockwise) << "\n";
      break;
    case MotionType::kVelocitySetpoint:
      o << "velocity = " << Vec(m.velocity) << "\ngain = " << Num(m.gain)
        << "\nmax_force = " << Num(m.max_force) << "\n";
      break;
    case MotionType::kForce:
      o << "force = " << Vec(m.force) << "\ntorque = " << Vec(m.torque)
        << "\nforce_in_body_frame = " << Bool(m.force_in_body_frame) << "\n";
      break;
  }
  if (m.kind != MotionType::kStatic && m.kind != MotionType::kWaypoints)
    o << "start_time = " << Num(m.start_time) << "\n";
  if (m.stop_time) o << "stop_time = " << Num(*m.stop_time) << "\n";
}

void WriteBody(std::ostream& o, const BodySpec& b) {
  const std::string section(ToString(b.kind));
  o << "\n[[" << section << "]]\n";
  o << "name = " << Str(b.name) << "\n";
  o << "shape = " << Shape(b.shape) << "\n";
  o << "position = " << Vec(b.position) << "\n";
  o << "orientation_deg = " << Vec(b.orientation_deg) << "\n";
  o << "velocity = " << Vec(b.velocity) << "\n";
  o << "conductivity = " << (b.insulating ? std::string("\"insulating\"") : Num(b.conductivity))
    << "\n";
  o << "mass = " << Auto(b.mass) << "\n";
  o << "inertia = " << (b.inertia ? Vec(*b.inertia) : std::string("\"auto\"")) << "\n";
  o << "drag_coefficient = " << Num(b.drag_coefficient) << "\n";
  o << "linear_damping = " << Num(b.linear_damping) << "\n";
  o << "angular_damping = " << Num(b.angular_damping) << "\n";
  o << "buoyancy = " << Num(b.buoyancy) << "\n";
  o << "present = " << Bool(b.present) << "\n";
  WriteMotion(o, section, b.motion);
}

std::string Pair(const ElectrodePairSpec& p) {
  return "{ plus = " + Vec(p.plus) + ", minus = " + Vec(p.minus) + " }";
}

void WriteDevice(std::ostream& o, const DeviceSpec& d) {
  const bool current = d.mode == DeviceMode::kCurrent;
  const bool mirror = d.role == DeviceRole::kMirror;
  o << "\n[[device]]\n";
  o << "name = " << Str(d.name) << "\n";
  o << "body = " << Str(d.body) << "\n";
  o << "mode = " << Str(std::string(ToString(d.mode))) << "\n";
  o << "role = " << Str(std::string(ToString(d.role))) << "\n";
  if (!current) o << "emit = " << Bool(d.emit) << "\nreceive = " << Bool(d.receive) << "\n";
  o << "enabled = " << Bool(d.enabled) << "\n";
  if (d.emitter) o << "emitter = " << Pair(*d.emitter) << "\n";
  if (d.receiver) o << "receiver = " << Pair(*d.receiver) << "\n";
  o << "electrode_radius = " << Num(d.electrode_radius) << "\n";

  if (!current && !mirror) {
    const OscillatorSpec& x = d.oscillator;
    o << "\n[device.oscillator]\n";
    o << "alpha = " << Num(x.alpha) << "\nx0 = " << Num(x.x0) << "\nk2 = " << Num(x.k2)
      << "\nk1 = " << Auto(x.k1) << "\n";
    if (x.k1_negative) o << "k1_negative = " << Num(*x.k1_negative) << "\n";
    o << "k1_offset = " << Num(x.k1_offset) << "\n";
    o << "k3 = " << Num(x.k3) << "\nk4 = " << Num(x.k4)
      << "\ndivergence_limit = " << Num(x.divergence_limit) << "\n";
  }
  const bool calibrates = !current && ((!mirror && !d.oscillator.k1) || (mirror && !d.mirror.gain));
  if (calibrates) {
    const CalibrationSpec& c = d.calibration;
    o << "\n[device.calibration]\n";
    o << "strategy = " << Str(std::string(ToString(c.strategy))) << "\n";
    o << "steps = " << c.steps << "\ndiscard = " << c.discard << "\n";
    if (c.strategy == CalibrationStrategy::kWorkingRegion)
      o << "working_region = [" << Num(c.working_region_min) << ", "
        << Num(c.working_region_max) << "]\n";
    if (c.strategy == CalibrationStrategy::kLookupTable)
      o << "table_bins = " << c.table_bins << "\n";
    o << "on_switch_on = " << Bool(c.on_switch_on) << "\n";
  }
  if (mirror) {
    o << "\n[device.mirror]\n";
    o << "delay = " << d.mirror.delay << "\ngain = " << Auto(d.mirror.gain)
      << "\noff_while_reading = " << Bool(d.mirror.off_while_reading) << "\n";
  }
  if (current) {
    const CurrentModeSpec& c = d.current;
    o << "\n[device.current]\n";
    o << "frequency = " << Num(c.frequency) << "\namplitude = " << Num(c.amplitude)
      << "\nphase_deg = " << Num(c.phase_deg) << "\nrms_window = " << Num(c.rms_window)
      << "\nsample_rate = " << Num(c.sample_rate) << "\n";
  }
  const DeviceClockSpec& k = d.clock;
  o << "\n[device.clock]\n";
  o << "period = " << Num(k.period) << "\nfrequency_offset = " << Num(k.frequency_offset)
    << "\ndrift = " << Num(k.drift) << "\nstart_phase = " << Num(k.start_phase)
    << "\njitter = " << Num(k.jitter)
    << "\npulse_duration = " << Num(k.pulse_duration.value_or(k.period))
    << "\nread_delay = " << Num(k.read_delay) << "\n";
  const HardwareSpec& h = d.hardware;
  o << "\n[device.hardware]\n";
  o << "k_dac = " << Auto(h.k_dac) << "\ndac_bits = " << h.dac_bits
    << "\ndac_voltage = " << Num(h.dac_voltage)
    << "\ncontact_resistance = " << Num(h.contact_resistance)
    << "\namplifier_gain = " << Num(h.amplifier_gain)
    << "\ngain_positive = " << Num(h.gain_positive)
    << "\ngain_negative = " << Num(h.gain_negative) << "\ninput_range = " << Num(h.input_range)
    << "\nhighpass_cutoff = " << Num(h.highpass_cutoff) << "\nnoise_rms = " << Num(h.noise_rms)
    << "\noffset = " << Num(h.offset) << "\nadc_bits = " << h.adc_bits
    << "\nadc_range = " << Num(h.adc_range) << "\nreceive_scale = " << Auto(h.receive_scale)
    << "\n";
}

void WriteEvent(std::ostream& o, const EventSpec& e) {
  o << "\n[[event]]\n";
  o << "time = " << Num(e.time) << "\naction = " << Str(std::string(ToString(e.action)))
    << "\ntarget = " << Str(e.target) << "\n";
  if (e.action == EventAction::kSet)
    o << "parameter = " << Str(e.parameter) << "\nvalue = " << Num(e.value) << "\n";
  if (e.action == EventAction::kInsertBody) {
    if (e.position) o << "position = " << Vec(*e.position) << "\n";
    if (e.orientation_deg) o << "orientation_deg = " << Vec(*e.orientation_deg) << "\n";
  }
}

void WriteOutput(std::ostream& o, const SceneSpec& scene) {
  const OutputSpec& out = scene.output;
  o << "\n[output]\n";
  o << "traces = " << Bool(out.traces) << "\ntrace_every = " << out.trace_every
    << "\nsummary = " << Bool(out.summary) << "\ncouplings = " << Bool(out.couplings)
    << "\nbodies = " << Bool(out.bodies) << "\nfields = " << Bool(out.fields) << "\n";
  for (const FieldMapSpec& f : out.field_maps) {
    o << "\n[[output.field_map]]\n";
    o << "times = " << List(f.times, NumRef) << "\n";
    o << "quantity = " << Str(std::string(ToString(f.quantity))) << "\n";
    o << "device = " << Str(f.device) << "\n";
    if (scene.field.dimension == 3)
      o << "slice_axis = " << Str(std::string(1, f.slice_axis))
        << "\nslice_position = " << Num(f.slice_position) << "\n";
    o << "width = " << f.width << "\nisolines = " << Bool(f.isolines) << "\n";
    if (f.vmin) o << "vmin = " << Num(*f.vmin) << "\nvmax = " << Num(*f.vmax) << "\n";
  }
  for (const PlotSpec& p : out.plots) {
    o << "\n[[output.plot]]\n";
    o << "name = " << Str(p.name) << "\nquantity = " << Str(std::string(ToString(p.quantity)))
      << "\ndevices = " << List(p.devices, StrRef) << "\noffsets = " << List(p.offsets, NumRef)
      << "\nfrom = " << Num(p.from) << "\n";
    if (p.to) o << "to = " << Num(*p.to) << "\n";
  }
}

}  // namespace

std::string WriteResolvedScene(const SceneSpec& scene) {
  std::ostringstream o;
  o << "# Resolved scene (every key, defaults filled in), written by shoal " << kVersion
    << "\n# from " << scene.source << ". Load it with `shoal run` like any scene.\n\n";
  o << "title = " << Str(scene.title) << "\n";
  o << "description = " << Str(scene.description) << "\n";

  const SimulationSpec& s = scene.simulation;
  o << "\n[simulation]\nduration = " << Num(s.duration) << "\ndt = " << Num(s.dt)
    << "\nseed = " << s.seed << "\n";
  const TankSpec& t = scene.tank;
  o << "\n[tank]\nsize = " << Vec(t.size) << "\nwater_conductivity = "
    << Num(t.water_conductivity) << "\nwater_density = " << Num(t.water_density)
    << "\nground_position = " << Vec(t.ground_position) << "\n";
  const FieldSpec& f = scene.field;
  o << "\n[field]\ndimension = " << f.dimension << "\ncell_size = " << Num(f.cell_size) << "\n";
  if (f.dimension == 2) o << "water_depth = " << Num(f.water_depth) << "\n";
  o << "solver = " << Str(std::string(ToString(f.solver))) << "\ntolerance = "
    << Num(f.tolerance) << "\ncalibration = " << Str(std::string(ToString(f.calibration)))
    << "\nresolve_distance = " << Num(f.resolve_distance)
    << "\nresolve_every = " << f.resolve_every << "\ninterpolate = " << Bool(f.interpolate)
    << "\ncoupling = " << Str(std::string(ToString(f.coupling))) << "\n";
  if (f.coupling == CouplingModel::kPerDipole)
    o << "reduction = " << Str(std::string(ToString(f.reduction))) << "\n";

  // [[auv]] entries first, then [[obstacle]], each in spec order (the loader's order).
  for (const BodySpec& b : scene.bodies)
    if (b.kind == BodyKind::kAuv) WriteBody(o, b);
  for (const BodySpec& b : scene.bodies)
    if (b.kind == BodyKind::kObstacle) WriteBody(o, b);
  for (const DeviceSpec& d : scene.devices) WriteDevice(o, d);
  for (const EventSpec& e : scene.events) WriteEvent(o, e);
  WriteOutput(o, scene);
  return o.str();
}

}  // namespace shoal::engine
