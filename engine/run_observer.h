#pragma once
/// Callbacks through which tools watch a run (render field maps, show progress) without the
/// engine depending on them. All pointers are valid only during the call.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "field/conductivity_map.h"
#include "field/field_solver.h"
#include "field/grid.h"
#include "field/shape.h"

namespace shoal::engine {

/// An electrode pair as drawn on a map (world frame).
struct ElectrodeMarker {
  std::string device;       ///< owning device name
  std::string role;         ///< "emitter" or "receiver"
  Eigen::Vector3d plus_W;   ///< [m]
  Eigen::Vector3d minus_W;  ///< [m]
};

/// The field at one instant: what a field map needs.
struct FieldSnapshot {
  double time = 0.0;                           ///< [s]
  std::string reason;                          ///< "start", "end" or "field_map"
  const field::Grid* grid = nullptr;
  const field::ConductivityMap* map = nullptr;
  /// Fields of the superposed drive at `time`: every emitter with the current it carries then.
  /// When all emitters are silent at `time`, each carries the current of its full-scale drive
  /// instead (dac_voltage / self-resistance; current mode: amplitude / self-resistance) and
  /// `full_scale_drive` is set, so that the map shows the geometry's field at the strength the
  /// hardware can give.
  const field::CellFields* fields = nullptr;
  bool full_scale_drive = false;
  /// Fields of single emitters at 1 A, by device name (only for FieldMapSpec::device requests).
  std::vector<std::pair<std::string, const field::CellFields*>> unit_fields;
  const std::vector<field::Shape>* shapes = nullptr;  ///< bodies at `time`
  std::vector<ElectrodeMarker> electrodes;
};

/// Progress of the run, reported about every 0.25 s of wall time.
struct ProgressInfo {
  double sim_time = 0.0;     ///< [s]
  double duration = 0.0;     ///< [s]
  double wall_seconds = 0.0; ///< since the start of the loop
  long resolves = 0;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// A field snapshot at the start, at the end, and at the times of `output.field_map`.
  virtual void OnFieldSnapshot(const FieldSnapshot& snapshot) { (void)snapshot; }
  virtual void OnProgress(const ProgressInfo& progress) { (void)progress; }
};

}  // namespace shoal::engine
