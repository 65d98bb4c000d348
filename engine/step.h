#pragma once
/// The coupled step (DESIGN.md "Data flow"): a function of (model, state) that advances the run
/// by one physics step of `simulation.dt`:
///   1. body events due at the step's start apply (engine/event_timeline.h);
///   2. Bullet moves the bodies (hydrodynamics, scripted paths, actuation, contacts);
///   3. if the re-solve rule fires (engine/field_coupling.h) the field is re-solved at the
///      step's end and the devices tick on their own clocks from the previous solve to it,
///      with the link matrices interpolated in time between the two solves (the bodies'
///      motion does not depend on the devices, so physics may run ahead of the devices).
/// Begin prepares t = 0 (first solve, devices switched on, t = 0 actions); Finish closes the
/// run (devices caught up to the last physics time).

#include "engine/model.h"
#include "engine/recorder.h"
#include "engine/state.h"
#include "engine/workspace.h"

namespace shoal::engine {

/// A fresh state and workspace for `m` at t = 0, before Begin: bodies present at t = 0 are in
/// the world, devices off. Throws InputError for a body the world cannot take.
void InitialState(const Model& m, State* s, Workspace* ws, Recorder* rec);

/// What Begin or one step did.
struct StepReport {
  bool solved = false;  ///< the field was re-solved at the step's end
  /// A field_map time fell in this step (Begin: a time 0): the caller takes a snapshot at
  /// `time`.
  bool map_due = false;
  double time = 0;      ///< [s] the step's end
};

/// t = 0: first solve, the enabled devices switched on (self-calibration sees the geometry),
/// device actions and body events at t = 0.
StepReport Begin(const Model& m, State* s, Workspace* ws, Recorder* rec);

/// Advances one physics step (see file comment). Requires Begin and s->step < m.steps.
StepReport Step(const Model& m, State* s, Workspace* ws, Recorder* rec);

/// Closes the interval since the last solve at `t`: re-solves the field (unless nothing changed
/// since a solve at `t`), advances the devices to `t`, and makes that solve the start of the
/// next interval.
void SolveAndAdvance(const Model& m, double t, State* s, Workspace* ws, Recorder* rec);

/// Brings the devices up to the bodies' time without a new solve (an interrupted run: the links
/// of the last solve are held), so that everything up to that instant is recorded.
void CatchUpDevices(const Model& m, State* s, Recorder* rec);

/// The physics time reached: s->step * dt (the duration at the last step).
double PhysicsTime(const Model& m, const State& s);

}  // namespace shoal::engine
