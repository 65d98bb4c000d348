#pragma once
/// The devices between two field solves (paper Sec. II-IV): each ticks on its own clock,
/// writes f(x_n) to its DAC (the pulse starts), reads xi^w through its receiver chain after
/// `clock.read_delay`, and iterates x_{n+1} = f(x_n) + k2 (xi^w - k1 xi^o) + k3 x_{n-1} +
/// k4 x_{n-2} (osc::DeviceUpdate). A mirror switches its emitter off, reads, then emits
/// gain * xi^w[n - delay]. Current-mode devices drive a sine and sample their current.
///
/// Receiver inputs (engine/coupling.h): after every change of a drive, I_C = Y (V_C - B V_P)
/// and u_Q = A V_P + R_QC I_C with the links at that instant (field_coupling.h LinksAt).
/// Device ticks, ADC reads, pulse ends, device events and current-mode samples are processed in
/// time order; ties: events, pulse ends, ticks, reads, samples, then device index.

#include "engine/model.h"
#include "engine/recorder.h"
#include "engine/state.h"

namespace shoal::engine {

/// The run state of every device at t = 0 (switched off; parameters from the scene).
std::vector<DeviceState> InitialDeviceStates(const Model& m);

/// Processes every device action with time <= t_end in order, then sets s->time = t_end.
void AdvanceDevices(const Model& m, double t_end, State* s, Recorder* rec);

/// Switches device `i` on at `t` (self-calibrates first when k1 is "auto"); no-op if it is
/// on or its body is not in the water.
void SwitchOn(const Model& m, int i, double t, State* s, Recorder* rec);
/// Switches device `i` off at `t` (stops emitting and ticking).
void SwitchOff(const Model& m, int i, double t, State* s, Recorder* rec);

/// Applies a device-level event (on/off, mirror on/off, set) at `t`. Sets `*contact_changed`
/// when an electrode's contact resistance changed (the field must be re-solved).
void ApplyDeviceEvent(const Model& m,
                      const EventSpec& e,
                      double t,
                      State* s,
                      Recorder* rec,
                      bool* contact_changed);

/// Sets parameter `name` (a kSettableDeviceParameters key) of `device` at s->time, as a `set`
/// event does (also between steps, for Python controllers). Throws InputError at `where` for
/// an unknown name.
void SetDeviceParameter(const Model& m,
                        int device,
                        std::string_view name,
                        double value,
                        const SourceLocation& where,
                        State* s,
                        Recorder* rec,
                        bool* contact_changed);

/// The end-of-run values of the device records (k_dac, k1 in use, mirror gain).
void FinishDeviceRecords(const Model& m, const State& s, Recorder* rec);

}  // namespace shoal::engine
