#include "engine/simulation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "engine/device_runtime.h"
#include "engine/field_coupling.h"

namespace shoal::engine {
namespace {

using Clock = std::chrono::steady_clock;

double Now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

}  // namespace

Simulation::Simulation(const SceneSpec& scene, const RunOptions& options, SimulationOptions so)
    : model_(CompileModel(scene, options)), recorder_(model_, so.keep_rows) {
  RunResult& r = recorder_.result();
  r.field.solver_reason = model_.field.choice.reason;
  r.field.solver = field::ToString(model_.field.choice.kind);
  r.field.grid_cells = model_.field.grid.num_cells();
  r.field.dimension = model_.scene.field.dimension;
  InitialState(model_, &state_, &ws_, &recorder_);
  // Keep the caller's stop flag (the model's copy of the options drops it).
  model_.options.stop_requested = options.stop_requested;
}

Simulation::~Simulation() = default;

void Simulation::AddSink(RecordSink* sink) { recorder_.AddSink(sink); }

const RunResult& Simulation::result() const { return recorder_.result(); }

double Simulation::time() const { return PhysicsTime(model_, state_); }

bool Simulation::done() const { return state_.step >= model_.steps; }

StepReport Simulation::Begin() {
  SHOAL_CHECK(!begun_) << "Begin() called twice";
  begun_ = true;
  wall_start_ = Now();
  return engine::Begin(model_, &state_, &ws_, &recorder_);
}

StepReport Simulation::Step() {
  SHOAL_CHECK(begun_ && !finished_) << "Step() needs Begin() and an unfinished run";
  if (done()) throw InputError("the run is complete (" + std::to_string(model_.steps) +
                               " steps); no further step");
  return engine::Step(model_, &state_, &ws_, &recorder_);
}

void Simulation::Finish(RunStatus status, const std::string& message) {
  if (finished_) return;
  finished_ = true;
  RunResult& r = recorder_.result();
  if (status != RunStatus::kFailed && begun_) {
    try {
      CatchUpDevices(model_, &state_, &recorder_);
    } catch (const std::exception& e) {
      status = RunStatus::kFailed;
      r.message = e.what();
    }
  }
  r.status = status;
  if (!message.empty()) r.message = message;
  if (status == RunStatus::kInterrupted) r.exit_code = 130;
  r.physics_substeps = ws_.world->num_substeps();
  r.sim_time = state_.time;
  if (begun_) r.times.total = Now() - wall_start_;
  FinishDeviceRecords(model_, state_, &recorder_);
}

void Simulation::Run(RunObserver* observer) {
  RunResult& r = recorder_.result();
  auto snapshot = [&](const char* reason) {
    if (!observer) return;
    const auto t0 = Clock::now();
    const FieldSnapshot& s = Snapshot(reason);
    const auto t1 = Clock::now();
    r.times.solve += std::chrono::duration<double>(t1 - t0).count();
    observer->OnFieldSnapshot(s);
    r.times.render += std::chrono::duration<double>(Clock::now() - t1).count();
  };
  const std::atomic<bool>* stop = model_.options.stop_requested;
  try {
    const StepReport first = Begin();
    snapshot("start");
    if (first.map_due) snapshot("field_map");
    double last_progress = Now();
    while (!done()) {
      if (stop && stop->load()) {
        std::ostringstream os;
        os << "interrupted by a signal at t = " << time() << " s";
        Finish(RunStatus::kInterrupted, os.str());
        return;
      }
      const StepReport rep = Step();
      if (rep.map_due) snapshot("field_map");
      if (observer && Now() - last_progress > 0.25) {
        last_progress = Now();
        observer->OnProgress({time(), model_.scene.simulation.duration, Now() - wall_start_,
                              r.field.resolves});
      }
    }
    snapshot("end");
    r.sim_time = model_.scene.simulation.duration;
    Finish(RunStatus::kComplete);
  } catch (const NumericalError& e) {
    Finish(RunStatus::kFailed, e.what());
    r.exit_code = 3;
  } catch (const InputError& e) {
    Finish(RunStatus::kFailed, e.what());
    r.exit_code = 2;
  }
}

Eigen::MatrixXd Simulation::Gains() {
  LinksAt(model_, state_.time, &state_);
  return CurrentGains(model_, state_);
}

Eigen::MatrixXd Simulation::TransferResistances() const {
  const int n = model_.num_devices();
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  const FieldCouplingState& f = state_.field;
  for (size_t e = 0; e < f.emitter_dev.size(); ++e) {
    const int j = f.emitter_dev[e];
    out(j, j) = f.self_R[static_cast<Eigen::Index>(e)];
    for (size_t q = 0; q < f.receiver_dev.size(); ++q) {
      const int i = f.receiver_dev[q];
      if (i != j) out(i, j) = f.R(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(e));
    }
  }
  return out;
}

field::CellFields Simulation::FieldNow(bool* full_scale) {
  SHOAL_CHECK(begun_) << "FieldNow() needs Begin()";
  if (state_.field.emitters.empty()) throw InputError("no emitter is in the water: no field");
  return DriveFields(model_, &state_, &ws_, state_.time, full_scale);
}

const FieldSnapshot& Simulation::Snapshot(const char* reason) {
  MakeSnapshot(model_, &state_, &ws_, time(), reason, &snapshot_fields_, &snapshot_units_,
               &snapshot_);
  return snapshot_;
}

void Simulation::CommandBodyVelocity(std::string_view name, const Eigen::Vector3d& v_W,
                                     const Eigen::Vector3d& w_W) {
  const int b = model_.scene.FindBody(name);
  if (b < 0) throw InputError("no body named '" + std::string(name) + "'");
  if (state_.bodies[b].world_id < 0) {
    throw InputError("body '" + std::string(name) + "' is not in the water");
  }
  ws_.world->CommandVelocity(state_.bodies[b].world_id, v_W, w_W);
}

void Simulation::SetDeviceParameter(std::string_view device, std::string_view parameter,
                                    double value) {
  const int i = model_.scene.FindDevice(device);
  if (i < 0) throw InputError("no device named '" + std::string(device) + "'");
  bool contact = false;
  SourceLocation where;
  where.file = "set_parameter(" + std::string(device) + ")";
  engine::SetDeviceParameter(model_, i, parameter, value, where, &state_, &recorder_, &contact);
  if (contact) state_.field.dirty = true;
}

}  // namespace shoal::engine
