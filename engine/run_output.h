#pragma once
/// The output folder of `shoal run` (docs/scene-format.md "Outputs"):
///   scene.resolved.toml  the scene with every default filled in (engine/scene_writer.h)
///   traces.csv           time,device,x,emitted,received[,impedance] per device tick
///   couplings.csv        time,emitter,receiver,transfer_resistance_ohm,gain[,dipole_gain]
///                        per field solve and emitter-receiver device pair
///   bodies.csv           time,body,x,y,z,qw,qx,qy,qz,vx,vy,vz per physics step
///   fields/*.vti + .json the field at each map time (VTK image data + bodies and electrodes)
///   fields.pvd           the series of fields/*.vti for ParaView
///   summary.json         per-device analysis, field statistics, timings, warnings, "status"
///   RUN_INCOMPLETE       present until the run completed: written first, removed last
/// The CSV files are streamed while the run goes (engine/recorder.h sinks) into temporary
/// files created exclusively in the folder, and renamed into place when the run ends, also
/// when it was interrupted or failed: everything recorded up to that moment is kept. Numbers
/// are printed in their shortest round-trip form (common/number_format.h).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "engine/recorder.h"
#include "engine/run_observer.h"
#include "engine/run_options.h"
#include "engine/run_result.h"
#include "engine/run_summary.h"
#include "engine/scene_spec.h"

namespace shoal::engine {

/// Name of the marker file of an unfinished run.
inline constexpr const char* kIncompleteMarker = "RUN_INCOMPLETE";

/// traces.csv header line (with "\n"): the impedance column only when the scene has a
/// current-mode device.
std::string TracesHeader(const SceneSpec& scene);
/// Appends one traces.csv row: x blank for current-mode rows, emitted blank for a device that
/// does not emit, impedance only in scenes with current-mode devices.
void AppendTraceRow(const SceneSpec& scene, const TraceRow& row, std::string* out);
/// traces.csv text of the rows kept in `result` (header included).
std::string TracesCsv(const SceneSpec& scene, const RunResult& result);

/// couplings.csv header and rows (dipole_gain only under coupling = "per-dipole").
std::string CouplingsHeader(const SceneSpec& scene);
void AppendCouplingRow(const SceneSpec& scene, const CouplingRow& row, std::string* out);
/// bodies.csv header and rows.
std::string BodiesHeader();
void AppendBodyRow(const SceneSpec& scene, const BodyRow& row, std::string* out);

/// What summary.json says besides the run's recordings.
struct SummaryNotes {
  std::vector<std::string> warnings;       ///< e.g. a figure that could not be written
  std::vector<std::string> figures;        ///< PNG files written
  std::vector<std::string> figure_errors;  ///< "<file>: <why>"
  bool interrupted_after_run = false;      ///< a signal arrived after the simulation ended
};

/// summary.json text (2-space indented).
std::string SummaryJson(const SceneSpec& scene,
                        const RunOptions& options,
                        const RunResult& result,
                        const RunSummary& summary,
                        const SummaryNotes& notes = {});

/// One saved field snapshot (fields/<stem>.vti and fields/<stem>.json).
struct SavedField {
  double time = 0.0;  ///< [s]
  std::string reason;
  std::string stem;   ///< file stem inside fields/
};

class RunFolder : public RecordSink {
 public:
  /// Creates `dir`, writes the marker, an "incomplete" summary.json and the resolved scene,
  /// and opens the CSV streams the scene's [output] asks for. Throws InputError naming the
  /// path when it cannot be written.
  RunFolder(const std::filesystem::path& dir, const SceneSpec& scene);
  ~RunFolder() override;

  void OnTrace(const TraceRow& row) override;
  void OnCoupling(const CouplingRow& row) override;
  void OnBody(const BodyRow& row) override;

  /// Saves the snapshot's fields when `output.fields` is on (a second snapshot at the same
  /// time is not written again). Returns the saved entry (stem empty when not saved).
  SavedField SaveSnapshot(const FieldSnapshot& snapshot);
  const std::vector<SavedField>& saved_fields() const { return saved_; }

  /// Renames the CSV files into place and writes fields.pvd: the primary results, written
  /// first (also for interrupted and failed runs). Returns the seconds spent.
  double CommitData();
  /// Writes summary.json (analysis of `result`, `notes`). Returns the seconds spent.
  double WriteSummary(const RunOptions& options, const RunResult& result,
                      const SummaryNotes& notes);
  /// Removes RUN_INCOMPLETE (a run that completed and was not interrupted).
  void MarkComplete();

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  const SceneSpec& scene_;
  std::unique_ptr<AtomicFileWriter> traces_, couplings_, bodies_;
  std::string line_;
  std::vector<SavedField> saved_;
};

}  // namespace shoal::engine
