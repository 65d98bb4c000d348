#pragma once
/// The output folder of `shoal run`:
///   scene.resolved.toml  the scene with every default filled in (engine/scene_writer.h)
///   traces.csv           time,device,x,emitted,received,impedance (see TraceRow)
///   summary.json         per-device analysis, field statistics, stage timings, "status"
///   RUN_INCOMPLETE       present until the run completed: written first, removed last
/// Every file is written atomically (temp + rename). A run that is interrupted or fails keeps
/// what it recorded, with "status": "interrupted" / "failed" and the marker in place.

#include <filesystem>
#include <string>

#include "engine/run_options.h"
#include "engine/run_result.h"
#include "engine/run_summary.h"
#include "engine/scene_spec.h"

namespace shoal::engine {

/// Name of the marker file of an unfinished run.
inline constexpr const char* kIncompleteMarker = "RUN_INCOMPLETE";

/// traces.csv text: header, then one row per TraceRow (%.17g; blank where not applicable).
std::string TracesCsv(const SceneSpec& scene, const RunResult& result);

/// summary.json text (2-space indented).
std::string SummaryJson(const SceneSpec& scene,
                        const RunOptions& options,
                        const RunResult& result,
                        const RunSummary& summary);

/// Creates `dir`, writes the marker, an "incomplete" summary.json and the resolved scene.
/// Throws InputError naming the path when it cannot be written.
void BeginRunOutput(const std::filesystem::path& dir, const SceneSpec& scene);

/// Writes traces.csv and summary.json; removes the marker only if the run completed. Returns
/// the seconds spent.
double FinishRunOutput(const std::filesystem::path& dir,
                       const SceneSpec& scene,
                       const RunOptions& options,
                       RunResult* result);

}  // namespace shoal::engine
