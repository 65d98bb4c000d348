// `shoal batch SWEEP -o RESULTS`: runs every point of a scene file's [sweep] (see
// tools/batch/sweep_spec.h for the syntax, docs/cluster.md for clusters), each as a
// `shoal run` child process in RESULTS/runs/<index>-<hash>/, in parallel on this machine
// (--jobs), across MPI ranks (under mpirun), or as one shard of a job array (--shard), and
// writes RESULTS/manifest.json and RESULTS/results.csv. `shoal batch --merge A B -o OUT`
// joins shard folders.
#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "engine/scene_loader.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/sweep_plot.h"
#include "tools/batch/batch_plan.h"
#include "tools/batch/interrupt.h"
#include "tools/batch/merge.h"
#include "tools/batch/progress.h"
#include "tools/batch/results_table.h"
#include "tools/batch/run_pool.h"
#include "tools/batch/scheduler_local.h"
#include "tools/batch/scheduler_mpi.h"
#include "tools/batch/shard.h"
#include "tools/batch/sweep_curve.h"
#include "tools/command_registry.h"

namespace {

using namespace shoal::batch;

struct BatchOptions {
  std::string sweep;
  std::string output;
  int jobs = 0;
  int threads_per_run = 0;
  std::string shard;
  std::vector<std::string> merge;
  bool dry_run = false;
};

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

// Every point scene goes through the engine's scene loader before any run starts.
void ValidateWithSceneLoader(const std::string& text, const std::string& name) {
  shoal::engine::ParseScene(text, name);
}

RunnerConfig MakeRunnerConfig(int jobs, int threads_per_run, int cores) {
  RunnerConfig config;
  config.command = {std::filesystem::read_symlink("/proc/self/exe").string(), "run"};
  config.threads_per_run = threads_per_run > 0 ? threads_per_run : std::max(1, cores / jobs);
  return config;
}

// Lists the runs that did not complete, then the totals.
void Report(const Manifest& manifest,
            const std::filesystem::path& results,
            const BatchOutcome& outcome,
            Progress* progress) {
  size_t listed = 0;
  for (const RunRecord& r : manifest.runs) {
    if (r.status == RunStatus::kComplete || r.status == RunStatus::kPending) continue;
    if (listed++ < 10) {
      fmt::print(stderr, "batch: run {} ({}) {}: {}\n", r.index, r.dir, ToString(r.status),
                 r.error.substr(0, r.error.find('\n')));
    }
  }
  const std::string message =
      fmt::format("{} of {} runs complete{}{}; results in {}", outcome.complete,
                  outcome.complete + outcome.not_complete,
                  outcome.not_complete
                      ? fmt::format(", {} not (details in manifest.json)", outcome.not_complete)
                      : "",
                  outcome.interrupt_signal
                      ? fmt::format(", interrupted by {}", SignalName(outcome.interrupt_signal))
                      : "",
                  (results / "results.csv").string());
  if (progress) {
    progress->Finish(message);
  } else {
    fmt::print(stderr, "batch: {}\n", message);
  }
}

// The [sweep.plot] curves: mean +- std of y per x over replicates (one curve per combination
// of the other swept parameters), as sweep_curve.csv and sweep_plot.png.
void WriteCurve(const Manifest& manifest, const std::filesystem::path& results) {
  if (manifest.plot_x.empty()) return;
  const ResultsTable table = BuildResultsTable(manifest, results);
  std::vector<std::string> group_by;
  for (const std::string& p : manifest.parameters) {
    if (p != manifest.plot_x) group_by.push_back(p);
  }
  const auto curves =
      SweepCurves(table, manifest.plot_x, manifest.plot_y, group_by,
                  shoal::SourceLocation{manifest.sweep_file + " [sweep.plot]", 0, 0});
  shoal::WriteFileAtomic(results / "sweep_curve.csv",
                         CurveCsv(curves, manifest.plot_x, manifest.plot_y));
  std::vector<shoal::render::SweepSeries> series;
  for (const LabelledCurve& c : curves) {
    shoal::render::SweepSeries s;
    s.label = c.label;
    for (const CurvePoint& p : c.points) {
      s.x.push_back(p.x);
      s.mean.push_back(p.mean);
      s.stddev.push_back(p.stddev);
    }
    series.push_back(std::move(s));
  }
  shoal::render::SweepPlotOptions options;
  options.frame.title = fmt::format("{} against {}", manifest.plot_y, manifest.plot_x);
  options.frame.subtitle =
      fmt::format("{}: mean and standard deviation over replicates",
                  std::filesystem::path(manifest.sweep_file).filename().string());
  options.x_label = manifest.plot_x;
  options.y_label = manifest.plot_y;
  try {
    shoal::render::Renderer renderer;
    shoal::render::WritePng(results / "sweep_plot.png",
                            shoal::render::RenderSweepPlot(renderer, series, options));
    fmt::print(stderr, "batch: {} against {}: {} and {}\n", manifest.plot_y, manifest.plot_x,
               (results / "sweep_curve.csv").string(), (results / "sweep_plot.png").string());
  } catch (const std::exception& e) {
    // The table is written; a missing plot must not hide it (but is reported).
    fmt::print(stderr, "batch: sweep_plot.png not drawn: {} (the curve is in {})\n", e.what(),
               (results / "sweep_curve.csv").string());
  }
}

int RunMerge(const BatchOptions& o) {
  std::vector<std::filesystem::path> inputs(o.merge.begin(), o.merge.end());
  const Manifest merged = MergeResults(inputs, o.output);
  const BatchOutcome outcome = [&] {
    BatchOutcome b;
    for (const RunRecord& r : merged.runs)
      (r.status == RunStatus::kComplete ? b.complete : b.not_complete)++;
    return b;
  }();
  Report(merged, o.output, outcome, nullptr);
  WriteCurve(merged, o.output);
  return ExitCode(outcome);
}

int RunMpi(const BatchOptions& o, int cores) {
  MpiSession session;
  const int node_cores = std::max(1, cores / session.local_size());
  const int jobs = o.jobs > 0 ? o.jobs : node_cores;
  RunPool pool(MakeRunnerConfig(jobs, o.threads_per_run, node_cores), jobs);
  const BatchOutcome outcome = RunBatchMpi(
      session,
      [&] {
        BatchPlan plan = PlanBatch(o.sweep, o.output, Shard{}, ValidateWithSceneLoader);
        fmt::print(stderr, "batch: {} MPI ranks x {} jobs\n", session.size(), jobs);
        return plan;
      },
      pool,
      [&](size_t pending, size_t skipped) {
        return std::make_unique<Progress>(pending, skipped, isatty(STDERR_FILENO) != 0);
      });
  if (outcome.interrupt_signal) session.Abandon();
  if (session.rank() != 0) {
    return outcome.interrupt_signal ? InterruptExitCode(outcome.interrupt_signal) : 0;
  }
  const Manifest manifest = ReadManifest(o.output);
  Report(manifest, o.output, outcome, nullptr);
  if (!outcome.interrupt_signal) WriteCurve(manifest, o.output);
  return ExitCode(outcome);
}

int RunBatch(const BatchOptions& o) {
  if (!o.merge.empty()) {
    if (!o.sweep.empty() || !o.shard.empty()) {
      throw shoal::InputError(shoal::SourceLocation{"--merge", 0, 0},
                              "--merge takes result folders only (no SWEEP, no --shard)");
    }
    return RunMerge(o);
  }
  if (o.sweep.empty()) {
    throw shoal::InputError(shoal::SourceLocation{"SWEEP", 0, 0},
                            "give a scene file with a [sweep] section, or --merge FOLDERS");
  }
  if (o.jobs < 0 || o.jobs > 4096) {
    throw shoal::InputError(shoal::SourceLocation{"--jobs", 0, 0},
                            fmt::format("{}; must be in [1, 4096] (0 = one per core)", o.jobs));
  }
  if (o.threads_per_run < 0 || o.threads_per_run > 4096) {
    throw shoal::InputError(
        shoal::SourceLocation{"--threads-per-run", 0, 0},
        fmt::format("{}; must be in [1, 4096] (0 = cores / jobs)", o.threads_per_run));
  }
  InstallInterruptHandlers();
  const int cores = AvailableCores();
  if (LaunchedByMpi()) {
    if (!o.shard.empty() || o.dry_run) {
      throw shoal::InputError(shoal::SourceLocation{"--shard", 0, 0},
                              "--shard and --dry-run are for runs outside mpirun");
    }
    return RunMpi(o, cores);
  }
  const Shard shard = o.shard.empty() ? Shard{} : ParseShard(o.shard);
  BatchPlan plan = PlanBatch(o.sweep, o.output, shard, ValidateWithSceneLoader);
  if (o.dry_run) {
    for (const RunRecord& r : plan.manifest.runs) {
      std::string values;
      for (size_t p = 0; p < r.values.size(); ++p)
        values += fmt::format(" {}={}", plan.manifest.parameters[p], r.values[p]);
      fmt::print("{} {}{} seed={} {}\n", r.index, r.dir, values,
                 r.seed ? std::to_string(*r.seed) : "-",
                 r.status == RunStatus::kComplete ? "complete" : "to run");
    }
    fmt::print(stderr, "batch: {} runs valid, {} to run\n", plan.manifest.runs.size(),
               plan.pending.size());
    return 0;
  }
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  RunPool pool(MakeRunnerConfig(jobs, o.threads_per_run, cores), jobs);
  Progress progress(plan.pending.size(), plan.manifest.runs.size() - plan.pending.size(),
                    isatty(STDERR_FILENO) != 0);
  const BatchOutcome outcome = RunBatchLocal(plan, pool, progress);
  Report(plan.manifest, o.output, outcome, &progress);
  if (!outcome.interrupt_signal) WriteCurve(plan.manifest, o.output);
  return ExitCode(outcome);
}

static shoal::tools::CommandRegistrar reg(
    "batch",
    "Run a parameter sweep ([sweep] in a scene file), locally, under MPI or as shards",
    [](CLI::App& sub) {
      auto o = std::make_shared<BatchOptions>();
      sub.add_option("SWEEP", o->sweep, "Scene file with a [sweep] section");
      sub.add_option("-o,--output", o->output, "Result folder (RESULTS)")->required();
      sub.add_option("-j,--jobs", o->jobs,
                     "Runs at once on this machine or rank (0: one per core)");
      sub.add_option("--threads-per-run", o->threads_per_run,
                     "OMP_NUM_THREADS of each run unless set (0: cores / jobs)");
      sub.add_option("--shard", o->shard,
                     "Run only shard K of N (K/N, 0-based; auto/N: Slurm array)");
      sub.add_option("--merge", o->merge, "Join these shard result folders into -o")
          ->expected(1, -1);
      sub.add_flag("--dry-run", o->dry_run, "Validate and list the runs, run nothing");
      return [o]() -> int { return RunBatch(*o); };
    });

}  // namespace
