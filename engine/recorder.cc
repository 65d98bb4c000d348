#include "engine/recorder.h"

namespace shoal::engine {

Recorder::Recorder(const Model& model, bool keep_rows) : model_(model), keep_rows_(keep_rows) {
  const SceneSpec& scene = model.scene;
  result_.duration = scene.simulation.duration;
  result_.devices.resize(scene.devices.size());
  for (size_t i = 0; i < scene.devices.size(); ++i) {
    const DeviceModel& d = model.devices[i];
    DeviceRecord& r = result_.devices[i];
    r.name = scene.devices[i].name;
    r.mode = d.current ? "current" : "potential";
    r.role = d.mirror ? "mirror" : "oscillator";
  }
}

void Recorder::Tick(int device, double t, double x, double emitted, double received) {
  DeviceRecord& rec = result_.devices[device];
  rec.tick_time.push_back(t);
  rec.x.push_back(x);
  rec.emitted.push_back(emitted);
  rec.received.push_back(received);
  const OutputSpec& out = model_.scene.output;
  if (!out.traces || (rec.x.size() - 1) % out.trace_every != 0) return;
  TraceRow row{t, device, x, emitted, received, 0.0, false, model_.scene.devices[device].emit};
  for (RecordSink* s : sinks_) s->OnTrace(row);
  if (keep_rows_) result_.traces.push_back(row);
}

void Recorder::RmsWindow(int device, double t, double volts, double amperes) {
  DeviceRecord& rec = result_.devices[device];
  rec.impedance.push_back(volts / amperes);
  rec.tick_time.push_back(t);
  if (!model_.scene.output.traces) return;
  TraceRow row{t, device, 0.0, volts, amperes, volts / amperes, true, true};
  for (RecordSink* s : sinks_) s->OnTrace(row);
  if (keep_rows_) result_.traces.push_back(row);
}

void Recorder::Couplings(const std::vector<CouplingRow>& rows) {
  if (!model_.scene.output.couplings) return;
  for (const CouplingRow& row : rows) {
    for (RecordSink* s : sinks_) s->OnCoupling(row);
  }
  if (keep_rows_) result_.couplings.insert(result_.couplings.end(), rows.begin(), rows.end());
}

void Recorder::Bodies(long step, const std::vector<BodyRow>& rows) {
  if (!model_.scene.output.bodies || step % model_.scene.output.trace_every != 0) return;
  for (const BodyRow& row : rows) {
    for (RecordSink* s : sinks_) s->OnBody(row);
  }
  if (keep_rows_) result_.bodies.insert(result_.bodies.end(), rows.begin(), rows.end());
}

}  // namespace shoal::engine
