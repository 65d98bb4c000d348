#pragma once
/// A run of a scene: the compiled Model, the State it advances and the Workspace that caches
/// the Bullet world and the field solver, stepped by engine/step.h and recorded by
/// engine/recorder.h. `shoal run` is Run(); Python and controllers drive it step by step:
///
///   Simulation sim(scene, options);
///   sim.Begin();                       // t = 0: first solve, devices on
///   while (!sim.done()) {
///     sim.Step();                      // one physics step of simulation.dt
///     Eigen::MatrixXd g = sim.Gains(); // what the devices use now
///     sim.CommandBodyVelocity("A1", v);
///   }
///   sim.Finish();
///
/// The coupled loop itself (DESIGN.md "Data flow") is described in engine/step.h, the devices
/// in engine/device_runtime.h, the field side in engine/field_coupling.h. Single-threaded apart
/// from the field solver; results are bitwise identical for any number of OpenMP threads when
/// the field solver is.

#include <memory>
#include <string_view>

#include "engine/model.h"
#include "engine/recorder.h"
#include "engine/run_observer.h"
#include "engine/run_options.h"
#include "engine/run_result.h"
#include "engine/scene_spec.h"
#include "engine/state.h"
#include "engine/step.h"
#include "engine/workspace.h"

namespace shoal::engine {

struct SimulationOptions {
  /// Keep every trace, coupling and body row in result() (Python, tests). A run folder streams
  /// them to disk through a RecordSink instead.
  bool keep_rows = true;
};

class Simulation {
 public:
  /// Compiles the scene and builds the world and the field solver (nothing is solved yet).
  /// Throws InputError for settings that cannot be simulated (citing the scene location).
  Simulation(const SceneSpec& scene, const RunOptions& options, SimulationOptions so = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Adds a sink that receives every row as it is recorded (not owned). Before Begin.
  void AddSink(RecordSink* sink);

  /// Runs to `simulation.duration` or until options.stop_requested: Begin, steps, Finish.
  /// Numerical failures and input errors found mid-run do not throw: they end the run with
  /// status kFailed and the message in result(), keeping every recording made so far. An
  /// interrupted run brings its devices up to the physics time reached first. `observer` (may
  /// be null) gets field snapshots (start, field_map times, end) and progress.
  void Run(RunObserver* observer);

  // ---- Step by step (errors throw: InputError, NumericalError). ----
  /// t = 0. Returns whether a field map is due at 0.
  StepReport Begin();
  /// One physics step. Requires Begin() and !done().
  StepReport Step();
  /// All steps taken.
  bool done() const;
  /// Closes the run: devices caught up to the physics time, end-of-run records, timings.
  /// `status` and `message` say how it ended.
  void Finish(RunStatus status = RunStatus::kComplete, const std::string& message = "");

  /// Physics time reached [s].
  double time() const;
  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  /// The recordings (valid during and after the run).
  const RunResult& result() const;

  /// The small-signal coupling gains g (devices x devices, receiver x emitter) the devices use
  /// at the current time (interpolated between solves like the devices see them).
  Eigen::MatrixXd Gains();
  /// Transfer resistances of the last field solve [Ohm], devices x devices (receiver x
  /// emitter; diagonal: the emitter's self-resistance, contact included); NaN where a device
  /// has no such port or is not in the water.
  Eigen::MatrixXd TransferResistances() const;
  /// The field of the drive at the current time on the last solve's geometry (see
  /// engine/field_coupling.h DriveFields); `full_scale` says whether emitters were silent.
  field::CellFields FieldNow(bool* full_scale);
  /// A snapshot of the current instant for renderers (pointers valid until the next call).
  const FieldSnapshot& Snapshot(const char* reason);

  /// Commands body `name` to move at `v_W` [m/s] from now on (engine/body_world.h
  /// CommandVelocity). Throws InputError for an unknown or absent body.
  void CommandBodyVelocity(std::string_view name, const Eigen::Vector3d& v_W,
                           const Eigen::Vector3d& w_W = Eigen::Vector3d::Zero());
  /// Sets a device parameter (a kSettableDeviceParameters key) now, as a `set` event would.
  /// Throws InputError for an unknown device or parameter.
  void SetDeviceParameter(std::string_view device, std::string_view parameter, double value);

 private:
  Model model_;
  State state_;
  Workspace ws_;
  Recorder recorder_;
  bool begun_ = false;
  bool finished_ = false;
  double wall_start_ = 0;
  field::CellFields snapshot_fields_;
  std::vector<field::CellFields> snapshot_units_;
  FieldSnapshot snapshot_;
};

}  // namespace shoal::engine
