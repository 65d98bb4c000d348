#pragma once
/// The scene's timeline of body and tank events: a body inserted into or removed from the
/// water, a body's conductivity, buoyancy or drag changed, the water's conductivity changed.
/// (Device events run inside the devices' own time line, engine/device_runtime.h.)
///
/// A body event at time t applies before the physics step that starts at t: the interval up
/// to t is first closed with the old geometry (field solved at t, devices advanced to t), then
/// the geometry changes and the field is solved again at t.

#include "engine/model.h"
#include "engine/recorder.h"
#include "engine/state.h"
#include "engine/workspace.h"

namespace shoal::engine {

/// Puts body `b` into the Bullet world at its state's position and orientation.
void InsertBodyIntoWorld(const Model& m, int b, State* s, Workspace* ws);

/// Applies every body event due at `t` (time <= t) in order.
void ApplyDueBodyEvents(const Model& m, double t, State* s, Workspace* ws, Recorder* rec);

}  // namespace shoal::engine
