#pragma once
/// The scene: everything a scene file (TOML) says, as plain data, with every default filled in
/// and the source location of every key kept, so that validation done later (by the engine,
/// the field or the oscillators) can still cite `file:line:col`.
///
/// Conventions (docs/scene-format.md is the user-facing reference of every key):
/// - SI units everywhere: m, s, kg, S/m, V, Ohm, Hz, N. Angles carry `_deg`.
/// - World frame W: right-handed, z up, gravity along -z. The water is the box
///   [-Lx/2, Lx/2] x [-Ly/2, Ly/2] x [-Lz/2, Lz/2] with `tank.size = [Lx, Ly, Lz]`; the free
///   surface is z = +Lz/2, the floor z = -Lz/2. All walls and the surface are insulating.
/// - Body frame B: origin at the body's reference point (its centre), x forward. Capsule and
///   cylinder axes lie along body x; box `size` is the full extent along body x, y, z.
/// - Orientation: `orientation_deg = [roll, pitch, yaw]`, R_WB = Rz(yaw) * Ry(pitch) * Rx(roll)
///   (see BodyRotation()); p_W = position_W + R_WB * p_B.
/// - 2D fields (`field.dimension = 2`) are depth-averaged over `field.water_depth` in the
///   x-y plane; z coordinates are then ignored by the field (bodies still live in 3D for
///   Bullet).
/// - "auto" values are std::nullopt.
///
/// Plain fields (not wrapped) so that sweeps and `set` events can change them; where each key
/// was written lives in the struct's `loc` (KeyLocations), keyed by the TOML key name.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/error.h"

namespace shoal::engine {

/// Where the keys of one TOML table were written.
struct KeyLocations {
  SourceLocation table;  ///< the table itself: its `[header]`, `[[header]]` or inline `{`
  /// key name -> where its value starts. Keys that were not written (defaulted) are absent.
  std::map<std::string, SourceLocation, std::less<>> keys;

  /// The key's location; the table's location when the key was defaulted.
  const SourceLocation& Of(std::string_view key) const {
    auto it = keys.find(key);
    return it == keys.end() ? table : it->second;
  }
  /// True when the key was written in the file (not defaulted).
  bool Has(std::string_view key) const { return keys.find(key) != keys.end(); }
  /// Where a value was written is not part of the value: specs that differ only in their
  /// locations compare equal.
  bool operator==(const KeyLocations&) const { return true; }
};

// ------------------------------------------------------------------------------------------
// [simulation]

/// `[simulation]`: the time axis of the run.
struct SimulationSpec {
  double duration = 1.0;  ///< [s] simulated time, (0, 3600]
  /// [s] physics step (Bullet, field re-solve check, recorder tick), [1e-5, 1]. Devices tick
  /// on their own clocks in between (DeviceClockSpec::period).
  double dt = 0.002;
  /// Master seed; every random stream derives from it via shoal::StreamSeed. [0, 2^63).
  std::uint64_t seed = 1;
  KeyLocations loc;
  bool operator==(const SimulationSpec&) const = default;
};

// ------------------------------------------------------------------------------------------
// [tank]

/// `[tank]`: the water volume (an insulating box, walls and surface).
struct TankSpec {
  Eigen::Vector3d size{0.6, 0.3, 0.3};  ///< [m] water extents Lx, Ly, Lz, each in [0.01, 100]
  double water_conductivity = 0.05;     ///< [S/m] sigma of the water, [0.005, 5]
  double water_density = 1000.0;        ///< [kg/m^3] for buoyancy and drag, [900, 1100]
  /// [m] world-frame point tied to 0 V (the paper's water is grounded). Must lie in the water
  /// (on a wall is fine). Default: the centre of the -x wall, (-Lx/2, 0, 0).
  Eigen::Vector3d ground_position{-0.3, 0.0, 0.0};
  KeyLocations loc;
  bool operator==(const TankSpec&) const = default;
};

// ------------------------------------------------------------------------------------------
// [field]

/// `field.solver`.
enum class FieldSolver { kAuto, kCholmod, kPfmg, kMultigrid };

/// `field.calibration`: what is added to the grid's transfer resistances
/// (field::TransferCalibration).
enum class FieldCalibration {
  kNone,             ///< the grid's R as solved
  kHomogeneousTank,  ///< R + (R_exact - R_grid) of the water-only tank (field/tank_calibration.h)
};

/// `field.coupling`: how the devices of a potential-mode network see each other.
enum class CouplingModel {
  /// Full hardware chain: DAC -> R_ij -> high-pass -> amplifier -> noise -> ADC (default).
  kHardware,
  /// Ideal linear coupling xi^w_i = sum_j g_ij xi^o_j with the small-signal gains g_ij of the
  /// chain (no filter, noise, saturation or quantisation).
  kMatrix,
  /// Paper eq:coupl121: xi^w_i = g_ii xi^o_i + sum_{j != i} g^j xi^o_j, with one gain per
  /// emitting dipole g^j reduced from the matrix g_ij (`field.reduction`).
  kPerDipole,
};

/// `field.reduction`: how the per-dipole gain g^j is formed from column j of g_ij.
enum class PerDipoleReduction {
  kMeanOverReceivers,  ///< "mean": g^j = mean over receivers i != j of g_ij
  kMaxOverReceivers,   ///< "max": g^j = the g_ij of largest magnitude over receivers i != j
};

/// `[field]`: the quasi-static conduction problem on a structured grid.
struct FieldSpec {
  int dimension = 3;          ///< 2 (depth-averaged sheet) or 3
  double cell_size = 0.005;   ///< [m] cubic cells, [1e-4, 0.1]; must give >= 4 cells per axis
  /// [m] sheet thickness of a 2D field (conductance per square = sigma * water_depth),
  /// (0, tank.size.z]. Default: tank.size.z. Ignored in 3D.
  double water_depth = 0.3;
  FieldSolver solver = FieldSolver::kAuto;  ///< auto: CHOLMOD in 2D / small 3D, multigrid above
  double tolerance = 1e-10;   ///< relative residual of iterative solves, [1e-14, 1e-3]
  /// Homogeneous-tank calibration of the transfer resistances (off by default: an electrode
  /// on a hull sits next to an insulator, which the calibration assumes away).
  FieldCalibration calibration = FieldCalibration::kNone;
  /// [m] re-solve when any body or electrode moved more than this since the last solve
  /// (rotations count as the largest displacement of the body's bounding sphere), [0, 1].
  double resolve_distance = 0.001;
  /// Also re-solve every N physics steps regardless of motion; 0 = only on motion. [0, 1e9]
  int resolve_every = 0;
  /// Interpolate the coupling gains linearly in time between two solves (true) or hold the
  /// last solved gains (false).
  bool interpolate = true;
  /// How receivers see emitters: the full hardware chain (default), the ideal gain matrix
  /// g_ij, or the paper's per-dipole gains g^j (eq:coupl121).
  CouplingModel coupling = CouplingModel::kHardware;
  /// coupling = per-dipole: g^j = mean (default) or largest-magnitude g_ij over receivers
  /// i != j that have a receiver. Giving it with another coupling model is an input error.
  PerDipoleReduction reduction = PerDipoleReduction::kMeanOverReceivers;
  KeyLocations loc;
  bool operator==(const FieldSpec&) const = default;
};

// ------------------------------------------------------------------------------------------
// Shapes and bodies: [[auv]], [[obstacle]]

/// Primitive shape kinds; kCompound holds primitive parts.
enum class ShapeType { kSphere, kBox, kCapsule, kCylinder, kCompound };

/// One primitive (never kCompound) at a pose in its parent's frame.
struct PrimitiveSpec {
  ShapeType kind = ShapeType::kSphere;
  double radius = 0.0;                          ///< [m] sphere, capsule, cylinder; > 0
  /// [m] capsule: length of the cylindrical part (total = length + 2 radius); cylinder: full
  /// length. Along the part's x axis. >= 0 (capsule), > 0 (cylinder).
  double length = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< [m] box full extents, each > 0
  Eigen::Vector3d offset_B = Eigen::Vector3d::Zero();  ///< [m] part origin in the body frame
  Eigen::Vector3d orientation_deg = Eigen::Vector3d::Zero();  ///< [deg] roll, pitch, yaw in B
  KeyLocations loc;
  bool operator==(const PrimitiveSpec&) const = default;
};

/// `shape = { kind = ..., ... }`: a primitive, or a compound of primitives (`parts`).
struct ShapeSpec {
  ShapeType kind = ShapeType::kSphere;
  /// kind != kCompound: exactly one part, the primitive itself (offset and orientation zero).
  /// kind == kCompound: the parts, >= 1.
  std::vector<PrimitiveSpec> parts;
  KeyLocations loc;
  bool operator==(const ShapeSpec&) const = default;
};

/// `motion.kind`.
enum class MotionType {
  kStatic,            ///< stays at its pose (still pushed by collisions if dynamic)
  kWaypoints,         ///< kinematic: piecewise-linear through `points` at `times`
  kConstantVelocity,  ///< kinematic: p(t) = p0 + v t, constant angular velocity
  kCircle,            ///< kinematic: horizontal circle about `center`
  kVelocitySetpoint,  ///< dynamic: a force F = m * gain * (v_set - v), |F| <= max_force
  kForce,             ///< dynamic: a constant applied world-frame force and torque
};

/// `motion.orient` for kinematic paths.
enum class MotionOrient {
  kFixed,  ///< keep the initial orientation
  kPath,   ///< yaw follows the horizontal direction of travel (body x along velocity)
};

/// `[auv.motion]` / `[obstacle.motion]`: how the body moves. Kinematic kinds move the body
/// exactly along the script (Bullet kinematic body); dynamic kinds integrate forces with the
/// hydrodynamics.
struct MotionSpec {
  MotionType kind = MotionType::kStatic;
  MotionOrient orient = MotionOrient::kFixed;
  // kWaypoints: the path starts at the body's initial `position` at t = 0 and passes
  // points[i] at times[i] (linear in between); times strictly increasing, times[0] > 0,
  // points.size() == times.size() >= 1. After the last time the body stays there.
  std::vector<Eigen::Vector3d> points;  ///< [m] world frame
  std::vector<double> times;            ///< [s]
  /// kConstantVelocity, kVelocitySetpoint: [m/s] world frame, each component |v| <= 10.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< [rad/s] kConstantVelocity
  // kCircle: position(t) = center + radius (cos th, sin th, 0) with
  // th = start_angle + 2 pi (t - start_time) / period for t >= start_time (clockwise: minus).
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m] world frame
  double radius = 0.0;                                ///< [m] > 0
  double period = 1.0;                                ///< [s] > 0, one revolution
  double start_angle_deg = 0.0;                       ///< [deg]
  bool clockwise = false;
  // kVelocitySetpoint
  double gain = 5.0;       ///< [1/s] > 0, tracking rate
  double max_force = 0.0;  ///< [N] >= 0; 0 = unlimited
  // kForce
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< [N] world frame (or body, see below)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< [N m] same frame as force
  bool force_in_body_frame = false;                  ///< kForce: force/torque given in B
  /// [s] kConstantVelocity, kCircle, kVelocitySetpoint, kForce: the motion starts here
  /// (before it the body holds its initial pose, or no actuation acts). [0, duration]
  double start_time = 0.0;
  /// [s] kVelocitySetpoint, kForce: actuation ends (nullopt: never). > start_time.
  std::optional<double> stop_time;
  KeyLocations loc;
  bool operator==(const MotionSpec&) const = default;
};

/// Body kinds: `[[auv]]` carries devices; `[[obstacle]]` is passive.
enum class BodyKind { kAuv, kObstacle };

/// `[[auv]]` or `[[obstacle]]`.
struct BodySpec {
  BodyKind kind = BodyKind::kAuv;
  std::string name;  ///< required, unique over all bodies and devices, [A-Za-z0-9_.-]+
  ShapeSpec shape;   ///< required
  Eigen::Vector3d position{0.0, 0.0, 0.0};        ///< [m] world frame, initial
  Eigen::Vector3d orientation_deg{0.0, 0.0, 0.0};  ///< [deg] roll, pitch, yaw, initial
  /// [m/s] initial world-frame velocity of a dynamic body (kStatic, kVelocitySetpoint,
  /// kForce); each component within [-10, 10].
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};
  /// Electrical: insulating (dielectric; the field treats it as sigma = 0) or conducting.
  bool insulating = true;
  double conductivity = 0.0;  ///< [S/m] when !insulating, (0, 1e8]
  /// [kg] > 0. nullopt ("auto"): neutrally buoyant, water_density * shape volume.
  std::optional<double> mass;
  /// [kg m^2] principal moments about body x, y, z, each > 0. nullopt ("auto"): uniform
  /// density over the shape.
  std::optional<Eigen::Vector3d> inertia;
  double drag_coefficient = 0.8;  ///< quadratic drag Cd (F = 1/2 rho Cd A |v| v), [0, 10]
  double linear_damping = 0.0;    ///< [N s/m] linear drag, >= 0
  double angular_damping = 0.01;  ///< [N m s/rad] rotational drag, >= 0
  /// Buoyant force over weight: 1 = neutral, > 1 floats up. [0, 10]
  double buoyancy = 1.0;
  /// Present in the water at t = 0. A body with present = false enters by an `insert_body`
  /// event (at its initial pose unless the event gives one).
  bool present = true;
  MotionSpec motion;
  KeyLocations loc;
  bool operator==(const BodySpec&) const = default;
};

// ------------------------------------------------------------------------------------------
// Devices: [[device]]

/// `device.mode`.
enum class DeviceMode {
  kPotential,  ///< emitter pair drives, a separate receiver pair senses (paper Parts 1-4)
  kCurrent,    ///< one pair drives a sine and senses its own current (paper Part 5)
};

/// `device.role` (potential mode only).
enum class DeviceRole {
  kOscillator,  ///< runs the map x' = x(2 - a x - a) + k2 (xi_w - k1 xi_o) (paper eq. 7)
  kMirror,      ///< electrical mirror: senses, then re-emits gain * xi_w[n - delay]
};

/// Two electrodes in the device frame: the carrying body's frame, or the world for a
/// body-less device.
struct ElectrodePairSpec {
  Eigen::Vector3d plus = Eigen::Vector3d::Zero();   ///< [m] E+ or R+
  Eigen::Vector3d minus = Eigen::Vector3d::Zero();  ///< [m] E- or R-
  KeyLocations loc;
  bool operator==(const ElectrodePairSpec&) const = default;
};

/// `k1` self-compensation strategy (paper Part 2).
enum class CalibrationStrategy {
  kSingle,         ///< one k1 = mean(xi_w / xi_o)
  kSign,           ///< k1^h for xi_o >= 0, k1^l for xi_o < 0 (paper: 0.13 / 0.03)
  kWorkingRegion,  ///< kSign, and x is clamped to `working_region` (paper strategy 1)
  kLookupTable,    ///< k1(x) tabulated over `table_bins` bins of x, linear (paper strategy 2)
};

/// `[device.oscillator]`: the map and its coupling terms.
struct OscillatorSpec {
  double alpha = 3.1;  ///< control parameter a, [-1, 4]
  double x0 = 0.1;     ///< initial state, [-2, 2]
  double k2 = 0.0;     ///< coupling coefficient on (xi_w - k1 xi_o), [-5, 5]
  /// Self-compensation k1. nullopt ("auto", the default for devices that both emit and
  /// receive): found by self-calibration (DeviceSpec::calibration). A number: used for both
  /// signs unless k1_negative is given. [-10, 10]. Devices that only emit or only receive
  /// default to 0 (nothing to compensate).
  std::optional<double> k1;
  /// k1 for emitted xi_o < 0 when k1 is a number (sign-dependent compensation; k1 then
  /// applies to xi_o >= 0). nullopt: = k1.
  std::optional<double> k1_negative;
  /// Added to k1 after calibration (or to the given k1): deliberately unbalances a device
  /// (paper Part 3, three devices in a line: "slightly unbalanced ... by varying k1"). [-10, 10]
  double k1_offset = 0.0;
  double k3 = 0.0;  ///< own delayed term k3 x[n-1] (paper eq. 13), [-5, 5]
  double k4 = 0.0;  ///< own delayed term k4 x[n-2], [-5, 5]
  /// |x| above this is divergence: NumericalError naming the device and time. [1, 1e6]
  double divergence_limit = 1e3;
  KeyLocations loc;
  bool operator==(const OscillatorSpec&) const = default;
};

/// `[device.calibration]`: finding k1 when `oscillator.k1 = "auto"`. The device iterates alone
/// (others silent, as in the paper where each device self-calibrates at switch-on) for
/// `steps` ticks, drops the first `discard`, and fits k1 = xi_w / xi_o by `strategy`.
struct CalibrationSpec {
  CalibrationStrategy strategy = CalibrationStrategy::kSign;
  int steps = 64;    ///< [ticks] [4, 100000]
  int discard = 16;  ///< [ticks] transient dropped, [0, steps - 2]
  /// [map units] kWorkingRegion: x is clamped to [min, max], min < 0 < max.
  double working_region_min = -0.2;
  double working_region_max = 0.2;
  int table_bins = 16;  ///< kLookupTable: bins over the calibrated x range, [2, 4096]
  /// Re-calibrate at every switch-on (true, the paper's practice) or only the first time.
  bool on_switch_on = true;
  KeyLocations loc;
  bool operator==(const CalibrationSpec&) const = default;
};

/// `[device.clock]`: the device's own step clock (paper: 2 ms steps).
struct DeviceClockSpec {
  double period = 0.002;  ///< [s] nominal step period, [1e-5, 10]
  /// [Hz] offset of the step rate: actual rate = 1/period + frequency_offset + drift * t
  /// (paper Part 3: clock dividers ~0.2 Hz apart). |offset| < 0.5 / period.
  double frequency_offset = 0.0;
  double drift = 0.0;        ///< [Hz/s] linear drift of the step rate
  double start_phase = 0.0;  ///< [periods] first tick at start_phase * period, [0, 1)
  double jitter = 0.0;       ///< [s] RMS random timing jitter per tick, [0, period / 10]
  /// [s] the emitter is driven for this long from each tick, (0, period]. The loader always
  /// fills it (= period when the file does not say).
  std::optional<double> pulse_duration;
  /// [s] after the tick the ADC samples the receiver, [0, period). The paper writes the DAC,
  /// then reads the ADC (DAC rise ~50 us, SPI ~20 us).
  double read_delay = 1e-4;
  KeyLocations loc;
  bool operator==(const DeviceClockSpec&) const = default;
};

/// `[device.hardware]`: the analogue chain (paper Sec. III/IV).
struct HardwareSpec {
  /// [codes per map unit] x -> DAC code; must keep |x| k_dac < 2^(dac_bits-1). nullopt
  /// ("auto"): 0.95 * 2^(dac_bits-1) / max|x| seen in calibration (or in the first 64 ticks).
  std::optional<double> k_dac;
  int dac_bits = 12;           ///< [4, 24]
  double dac_voltage = 5.0;    ///< [V] each output 0..dac_voltage, +-dac_voltage across the pair
  double contact_resistance = 100.0;  ///< [Ohm] per electrode (electrode-water interface), >= 0
  double amplifier_gain = 10.0;       ///< receiver instrumentation amplifier gain, (0, 1e6]
  /// Gain multipliers for positive / negative inputs (asymmetric OpAmp, paper Part 2).
  double gain_positive = 1.0;  ///< (0, 10]
  double gain_negative = 1.0;  ///< (0, 10]
  double input_range = 10.0;   ///< [V] amplifier saturates at +-input_range, (0, 1000]
  double highpass_cutoff = 16.0;  ///< [Hz] first-order receiver high-pass; 0 = none, [0, 1e5]
  double noise_rms = 0.005;   ///< [V] white Gaussian noise at the ADC input, [0, 10]
  double offset = -0.007;     ///< [V] bias at the ADC input (paper: about -0.007 V), [-10, 10]
  int adc_bits = 12;          ///< [0, 24]; 0 = ideal ADC (no quantisation)
  double adc_range = 10.0;    ///< [V] ADC full scale +-adc_range, (0, 1000]
  /// [V per map unit] xi_w = V_adc / receive_scale. nullopt ("auto"): the emit scale
  /// k_dac * dac_voltage / 2^(dac_bits-1), so xi_w / xi_o is a voltage ratio.
  std::optional<double> receive_scale;
  KeyLocations loc;
  bool operator==(const HardwareSpec&) const = default;
};

/// `[device.mirror]` (role = "mirror"): emits gain * xi_w[n - delay]. delay 1, gain auto
/// gives the paper's "-x_{n-1}"; delay 0 the non-delayed "-x_n"; a number k gives
/// k * sum_j g^j x^j[n - delay] (paper eq. 12).
struct MirrorSpec {
  int delay = 1;  ///< gamma [ticks], [0, 1000]
  /// nullopt ("auto"): -1 / g_hat with g_hat the calibrated transfer from the strongest
  /// emitter to the mirror, so the mirror returns -x[n - delay] of that emitter. A number:
  /// used as is, [-1e6, 1e6].
  std::optional<double> gain;
  /// Emitter switched off (high impedance) while the ADC reads (paper Part 4 practice).
  bool off_while_reading = true;
  KeyLocations loc;
  bool operator==(const MirrorSpec&) const = default;
};

/// `[device.current]` (mode = "current"): fixed-frequency sine drive, RMS impedance sensing.
struct CurrentModeSpec {
  double frequency = 100.0;    ///< [Hz] [70, 450] (paper Part 5)
  double amplitude = 1.0;      ///< [V] drive amplitude across the pair, (0, 10]
  double phase_deg = 0.0;      ///< [deg] drive phase at t = 0
  double rms_window = 0.05;    ///< [s] RMS window of the impedance output, >= 2 / frequency
  double sample_rate = 20000;  ///< [Hz] current sampling, >= 10 * frequency, <= 1e6
  KeyLocations loc;
  bool operator==(const CurrentModeSpec&) const = default;
};

/// `[[device]]`.
struct DeviceSpec {
  std::string name;  ///< required, unique
  /// Carrying body (an `[[auv]]` name); electrodes are then in its body frame. Empty: the
  /// device is fixed in the world (a holder in the tank) and its electrodes are world-frame.
  /// (The file may place a body-less device with `position` / `orientation_deg`; the loader
  /// folds that holder frame into the electrode coordinates.)
  std::string body;
  DeviceMode mode = DeviceMode::kPotential;
  DeviceRole role = DeviceRole::kOscillator;
  bool emit = true;     ///< drives its emitter (false: listens only, paper Part 1 / 3)
  bool receive = true;  ///< reads its receiver (false: xi_w = 0, paper Part 1 sender)
  bool enabled = true;  ///< switched on at t = 0 (events switch it later)
  /// Emitter E+/E- (potential) or the driving/sensing pair (current). Required when it
  /// emits, and always in current mode.
  std::optional<ElectrodePairSpec> emitter;
  /// Receiver R+/R- (potential mode). Required when it receives; absent in current mode.
  std::optional<ElectrodePairSpec> receiver;
  double electrode_radius = 0.002;  ///< [m] spherical electrodes, [1e-5, 0.05]
  OscillatorSpec oscillator;
  CalibrationSpec calibration;
  DeviceClockSpec clock;
  HardwareSpec hardware;
  MirrorSpec mirror;           ///< meaningful when role == kMirror
  CurrentModeSpec current;     ///< meaningful when mode == kCurrent
  KeyLocations loc;
  bool operator==(const DeviceSpec&) const = default;
};

// ------------------------------------------------------------------------------------------
// Events: [[event]]

/// `event.action`.
enum class EventAction {
  kDeviceOn,
  kDeviceOff,
  kMirrorOn,     ///< target must be a mirror device
  kMirrorOff,
  kSet,          ///< set `parameter` of `target` to `value`
  kInsertBody,   ///< put body `target` into the water (at `position`/`orientation_deg` if given)
  kRemoveBody,   ///< take body `target` out of the water (its devices stop)
};

/// `[[event]]`: something that happens at a time. Events at equal times apply in file order,
/// before the physics step that starts at that time.
struct EventSpec {
  double time = 0.0;  ///< [s] [0, simulation.duration]
  EventAction action = EventAction::kDeviceOn;
  /// A device name (device/mirror on/off, set on a device), a body name (insert/remove, set
  /// on a body), or "tank" (set on the tank).
  std::string target;
  /// kSet: dotted parameter path relative to the target, one of kSettableParameters.
  std::string parameter;
  double value = 0.0;  ///< kSet: new value, in the parameter's SI unit; range as its key
  std::optional<Eigen::Vector3d> position;         ///< kInsertBody [m] world frame
  std::optional<Eigen::Vector3d> orientation_deg;  ///< kInsertBody [deg]
  KeyLocations loc;
  bool operator==(const EventSpec&) const = default;
};

/// What a `set` event may change, per target kind (dotted paths as in the scene file).
inline constexpr std::string_view kSettableDeviceParameters[] = {
    "oscillator.alpha",    "oscillator.k1",         "oscillator.k1_negative",
    "oscillator.k2",       "oscillator.k3",         "oscillator.k4",
    "clock.period",        "clock.frequency_offset", "clock.drift",
    "hardware.k_dac",      "hardware.amplifier_gain", "hardware.gain_positive",
    "hardware.gain_negative", "hardware.noise_rms",  "hardware.offset",
    "hardware.contact_resistance", "mirror.gain",  "mirror.delay",
    "current.frequency",   "current.amplitude",
};
inline constexpr std::string_view kSettableBodyParameters[] = {
    "conductivity",  ///< also makes an insulating body conducting
    "buoyancy",
    "drag_coefficient",
};
inline constexpr std::string_view kSettableTankParameters[] = {
    "water_conductivity",
};

// ------------------------------------------------------------------------------------------
// [output]

/// Field quantity of a map.
enum class FieldQuantity { kPotential, kFieldMagnitude, kCurrentDensity };

/// `[[output.field_map]]`: PNG maps of the field at given times.
struct FieldMapSpec {
  std::vector<double> times;  ///< [s] each in [0, duration], >= 1
  FieldQuantity quantity = FieldQuantity::kPotential;
  /// Emitting device whose unit-drive field is shown; empty: the superposition of all devices
  /// as driven at that time.
  std::string device;
  /// 3D: the slice plane normal axis ('x', 'y' or 'z') and its world coordinate [m].
  char slice_axis = 'z';
  double slice_position = 0.0;
  int width = 800;    ///< [px] [64, 8192]; height follows the aspect ratio
  bool isolines = true;
  /// Colour range [quantity unit]; nullopt ("auto"): one range fitted over the run's maps of
  /// the same quantity and drive (render/color_range.h). Both or neither, vmin < vmax.
  std::optional<double> vmin, vmax;
  KeyLocations loc;
  bool operator==(const FieldMapSpec&) const = default;
};

/// Trace quantity of a plot.
enum class TraceQuantity {
  kX,            ///< the map state x_n
  kEmitted,      ///< xi_o (map units)
  kReceived,     ///< xi_w (map units)
  kCompensated,  ///< xi_w - k1 xi_o (paper fig:coeffk10)
  kImpedance,    ///< current mode: RMS impedance [Ohm]
  kRatio,        ///< xi_w / xi_o, the raw k1 estimate (paper fig:coeffk1)
};

/// `[[output.plot]]`: a PNG time-series plot.
struct PlotSpec {
  std::string name;                  ///< file stem, required, unique
  TraceQuantity quantity = TraceQuantity::kX;
  std::vector<std::string> devices;  ///< empty: all devices
  /// Added to each device's values for a stacked view (paper: "0.5 is added to values from
  /// D2"); empty or one per device.
  std::vector<double> offsets;
  double from = 0.0;                 ///< [s]
  std::optional<double> to;          ///< [s] nullopt: duration
  KeyLocations loc;
  bool operator==(const PlotSpec&) const = default;
};

/// `[output]`.
struct OutputSpec {
  bool traces = true;       ///< traces.csv: one row per device tick
  /// Keep every N-th tick in traces.csv and every N-th physics step in bodies.csv, [1, 1e9].
  int trace_every = 1;
  bool summary = true;      ///< summary.json
  bool couplings = true;    ///< couplings.csv: R and g per field solve and device pair
  bool bodies = true;       ///< bodies.csv: body poses and velocities per physics step
  /// fields/*.vti + fields.pvd: the field of every map time (start, field_map times, end)
  bool fields = true;
  std::vector<FieldMapSpec> field_maps;
  std::vector<PlotSpec> plots;
  KeyLocations loc;
  bool operator==(const OutputSpec&) const = default;
};

// ------------------------------------------------------------------------------------------

/// A whole scene. Produced by LoadScene (scene_loader.h); geometry checked by
/// ValidateSceneGeometry (scene_validation.h).
struct SceneSpec {
  std::string source;  ///< the file name as given (or a pseudo-name for in-memory text)
  std::string title;        ///< optional, free text
  std::string description;  ///< optional, free text
  SimulationSpec simulation;
  TankSpec tank;
  FieldSpec field;
  std::vector<BodySpec> bodies;  ///< [[auv]] then [[obstacle]] entries, each in file order
  std::vector<DeviceSpec> devices;
  std::vector<EventSpec> events;  ///< sorted by time (stable: file order at equal times)
  OutputSpec output;
  KeyLocations loc;  ///< top-level keys
  bool operator==(const SceneSpec&) const = default;

  /// Index into bodies/devices by name, or -1.
  int FindBody(std::string_view name) const {
    for (size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == name) return static_cast<int>(i);
    return -1;
  }
  int FindDevice(std::string_view name) const {
    for (size_t i = 0; i < devices.size(); ++i)
      if (devices[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

/// R_WB for `orientation_deg = [roll, pitch, yaw]`: Rz(yaw) * Ry(pitch) * Rx(roll).
inline Eigen::Matrix3d BodyRotation(const Eigen::Vector3d& orientation_deg) {
  const double k = 3.14159265358979323846 / 180.0;
  return (Eigen::AngleAxisd(orientation_deg.z() * k, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(orientation_deg.y() * k, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(orientation_deg.x() * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// ---- Enum names as written in scene files. Defined in scene_spec.cc for every enum above.

/// The scene-file name of an enumerator (e.g. FieldSolver::kPfmg -> "pfmg").
std::string_view ToString(FieldSolver v);
std::string_view ToString(FieldCalibration v);
std::string_view ToString(CouplingModel v);       ///< "hardware" / "matrix" / "per-dipole"
std::string_view ToString(PerDipoleReduction v);  ///< "mean" / "max"
std::string_view ToString(ShapeType v);
std::string_view ToString(MotionType v);
std::string_view ToString(MotionOrient v);
std::string_view ToString(BodyKind v);
std::string_view ToString(DeviceMode v);
std::string_view ToString(DeviceRole v);
std::string_view ToString(CalibrationStrategy v);
std::string_view ToString(EventAction v);
std::string_view ToString(FieldQuantity v);
std::string_view ToString(TraceQuantity v);

/// The enumerator named `name` in scene files, or nullopt. E is any enum above.
template <class E>
std::optional<E> ParseEnum(std::string_view name);

/// All scene-file names of enum E, in declaration order (for "allowed: ..." messages).
template <class E>
std::vector<std::string_view> EnumNames();

}  // namespace shoal::engine
