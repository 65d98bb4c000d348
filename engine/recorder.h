#pragma once
/// What a run records, as it happens: device ticks (traces.csv rows and the per-device series
/// the summary analyses), the coupling matrices at every field solve (couplings.csv), body
/// poses at every physics step (bodies.csv), and the run's statistics (RunResult). Rows go to
/// the sinks the moment they are made, so a sink that streams them to disk keeps everything
/// recorded up to an interrupt; RunResult keeps them in memory only when asked (Python, tests).

#include <vector>

#include "engine/model.h"
#include "engine/run_result.h"

namespace shoal::engine {

/// Receives rows as they are recorded. Default implementations ignore them.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void OnTrace(const TraceRow& row) { (void)row; }
  virtual void OnCoupling(const CouplingRow& row) { (void)row; }
  virtual void OnBody(const BodyRow& row) { (void)row; }
};

class Recorder {
 public:
  /// `keep_rows`: also keep every row in result().traces / couplings / bodies.
  Recorder(const Model& model, bool keep_rows);

  /// Adds a sink (not owned; must outlive the recording).
  void AddSink(RecordSink* sink) { sinks_.push_back(sink); }

  /// A potential-mode tick of device `device` at `t`: its x_n, emitted xi^o (ignored when the
  /// device does not emit) and received xi^w.
  void Tick(int device, double t, double x, double emitted, double received);
  /// A current-mode RMS window of `device` ending at `t`: drive voltage [V] and current [A].
  void RmsWindow(int device, double t, double volts, double amperes);
  /// The couplings of one field solve.
  void Couplings(const std::vector<CouplingRow>& rows);
  /// The bodies at the end of physics step `step` (0 = the start); honours trace_every.
  void Bodies(long step, const std::vector<BodyRow>& rows);

  RunResult& result() { return result_; }
  const RunResult& result() const { return result_; }

 private:
  const Model& model_;
  bool keep_rows_;
  std::vector<RecordSink*> sinks_;
  RunResult result_;
};

}  // namespace shoal::engine
