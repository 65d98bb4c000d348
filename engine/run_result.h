#pragma once
/// What a run produced: per-device recordings, the trace rows, field and timing statistics, and
/// how the run ended. Plain data; engine/run_output.h writes it to disk.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace shoal::engine {

/// How a run ended.
enum class RunStatus {
  kComplete,     ///< reached simulation.duration
  kInterrupted,  ///< stop requested (SIGINT/SIGTERM): outputs so far, marked incomplete
  kFailed,       ///< numerical failure (or bad input discovered mid-run): marked incomplete
};
/// "complete" / "interrupted" / "failed".
const char* ToString(RunStatus s);

/// One row of traces.csv. Potential mode: x, emitted (xi^o), received (xi^w) in map units at a
/// device tick. Current mode: one row per RMS window, emitted = RMS drive voltage [V],
/// received = RMS current [A], impedance = their ratio [Ohm].
struct TraceRow {
  double time = 0.0;  ///< [s] tick time, or end of the RMS window
  int device = 0;     ///< index into the scene's devices
  double x = 0.0;
  double emitted = 0.0;
  double received = 0.0;
  double impedance = 0.0;
  bool current_mode = false;  ///< x is blank and impedance is set in the CSV
  bool emits = true;          ///< false: the device does not emit (emitted is blank)
};

/// One row of couplings.csv: at a field solve, the coupling from an emitting device to a
/// receiving device. R = (phi(R+) - phi(R-)) / I with I entering the emitter's E+; for
/// emitter == receiver, R is the emitting pair's self-resistance V(E+) - V(E-) per ampere
/// (contact resistance included).
struct CouplingRow {
  double time = 0.0;     ///< [s] solve time
  int emitter = 0;       ///< device index
  int receiver = 0;      ///< device index
  double transfer_resistance = 0.0;  ///< [Ohm]
  /// The gain the receiver uses for this emitter's map value (engine/coupling.h: the chain's
  /// small-signal g_ij; per-dipole: g^j for other emitters). NaN where no gain applies
  /// (current-mode ports, a device without receiver).
  double gain = 0.0;
  /// coupling = "per-dipole": the emitter's g^j (NaN otherwise).
  double dipole_gain = 0.0;
};

/// One row of bodies.csv: a body's pose and velocity, world frame, after a physics step.
struct BodyRow {
  double time = 0.0;  ///< [s]
  int body = 0;       ///< scene body index
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                 ///< [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();      ///< body -> world
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();                 ///< [m/s]
};

/// Recordings and calibration results of one device.
struct DeviceRecord {
  std::string name;
  std::string mode;  ///< "potential" / "current"
  std::string role;  ///< "oscillator" / "mirror"
  std::vector<double> tick_time;  ///< [s] per tick (potential mode)
  std::vector<double> x;          ///< x_n per tick
  std::vector<double> emitted;    ///< xi^o_n per tick
  std::vector<double> received;   ///< xi^w_n per tick
  std::vector<double> impedance;  ///< [Ohm] per RMS window (current mode)
  double k1_positive = 0.0, k1_negative = 0.0;  ///< compensation in use at the end
  std::string k1_source;          ///< "self-calibration", "scene" or "none"
  int calibrations = 0;           ///< self-calibrations run
  double calibration_residual_rms = 0.0;  ///< of the last self-calibration [map units]
  double k_dac = 0.0;             ///< in use at the end
  long dac_clipped = 0;           ///< ticks whose code was clamped (|x| k_DAC >= 2^(bits-1))
  long saturated = 0;             ///< ADC samples at which the amplifier saturated
  double mirror_gain = 0.0;       ///< in use (mirror role)
};

/// Field statistics.
struct FieldRunStats {
  long resolves = 0;          ///< conductivity updates + transfer solves
  long rhs_solved = 0;        ///< right-hand sides
  long iterations = 0;        ///< iterative-solver iterations (0 for CHOLMOD)
  std::string solver;         ///< solver name
  std::string solver_reason;  ///< why it was chosen
  long grid_cells = 0;
  int dimension = 0;
  double max_changed_cells = 0;  ///< largest number of changed cells in one update
};

/// Wall-clock seconds per stage.
struct StageTimes {
  double physics = 0, rasterisation = 0, solve = 0, oscillators = 0, io = 0, render = 0;
  double total = 0;
};

struct RunResult {
  RunStatus status = RunStatus::kComplete;
  std::string message;         ///< failure or interruption reason ("" when complete)
  int exit_code = 0;           ///< 0, 2 (bad input found mid-run), 3 (numerical), 130/143
  double sim_time = 0.0;       ///< [s] simulated time reached
  double duration = 0.0;       ///< [s] requested
  long physics_steps = 0;
  long physics_substeps = 0;
  int max_contacts = 0;
  std::vector<DeviceRecord> devices;
  /// Rows, kept in memory only when the recorder was asked to (engine/recorder.h); a run
  /// folder streams them to its CSV files instead.
  std::vector<TraceRow> traces;
  std::vector<CouplingRow> couplings;
  std::vector<BodyRow> bodies;
  FieldRunStats field;
  StageTimes times;
};

}  // namespace shoal::engine
