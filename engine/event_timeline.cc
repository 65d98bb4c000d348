#include "engine/event_timeline.h"

#include "common/error.h"
#include "engine/device_runtime.h"
#include "engine/field_coupling.h"
#include "engine/scene_bodies.h"
#include "engine/step.h"

namespace shoal::engine {
namespace {

// The scene's body with the state's parameters and pose.
BodySpec CurrentBody(const Model& m, const State& s, int b) {
  BodySpec spec = m.scene.bodies[b];
  const BodyRunState& body = s.bodies[b];
  spec.insulating = body.insulating;
  spec.conductivity = body.conductivity;
  spec.buoyancy = body.buoyancy;
  spec.drag_coefficient = body.drag_coefficient;
  spec.position = body.position;
  spec.orientation_deg = body.orientation_deg;
  return spec;
}

void ApplyBodyEvent(const Model& m, const EventSpec& e, double t, State* s, Workspace* ws,
                    Recorder* rec) {
  // Close the interval with the pre-event geometry, then change it.
  SolveAndAdvance(m, t, s, ws, rec);
  const int b = m.scene.FindBody(e.target);
  switch (e.action) {
    case EventAction::kInsertBody:
      if (b >= 0 && s->bodies[b].world_id < 0) {
        if (e.position) s->bodies[b].position = *e.position;
        if (e.orientation_deg) s->bodies[b].orientation_deg = *e.orientation_deg;
        InsertBodyIntoWorld(m, b, s, ws);
        SolveField(m, t, s, ws, rec);
        s->field.prev = s->field.next;
        for (int i = 0; i < m.num_devices(); ++i) {
          if (m.devices[i].body == b && m.scene.devices[i].enabled) SwitchOn(m, i, t, s, rec);
        }
      }
      break;
    case EventAction::kRemoveBody:
      if (b >= 0 && s->bodies[b].world_id >= 0) {
        ws->world->RemoveBody(s->bodies[b].world_id);
        s->bodies[b].world_id = -1;
        s->field.dirty = true;
        for (int i = 0; i < m.num_devices(); ++i) {
          if (m.devices[i].body == b) SwitchOff(m, i, t, s, rec);
        }
      }
      break;
    case EventAction::kSet:
      if (e.target == "tank") {
        SHOAL_CHECK(e.parameter == "water_conductivity") << e.parameter;
        s->field.water_conductivity = e.value;
        RebuildFieldSolver(m, s, ws, rec);
      } else {
        SHOAL_CHECK(b >= 0) << e.target;
        BodyRunState& body = s->bodies[b];
        if (e.parameter == "conductivity") {
          body.insulating = false;
          body.conductivity = e.value;
        } else if (e.parameter == "buoyancy") {
          body.buoyancy = e.value;
        } else if (e.parameter == "drag_coefficient") {
          body.drag_coefficient = e.value;
        } else {
          throw InputError(e.loc.Of("parameter"), "event 'set' on body '" + e.target +
                                                      "': unknown parameter '" + e.parameter + "'");
        }
        if (body.world_id >= 0) {
          ws->world->SetHydro(body.world_id,
                              MakeBodyModel(m.scene, CurrentBody(m, *s, b), m.options).hydro);
        }
      }
      s->field.dirty = true;
      break;
    default: SHOAL_CHECK(false) << "device event in the body queue"; break;
  }
  if (s->field.dirty) {
    SolveField(m, t, s, ws, rec);
    s->field.prev = s->field.next;
  }
}

}  // namespace

void InsertBodyIntoWorld(const Model& m, int b, State* s, Workspace* ws) {
  const BodySpec spec = CurrentBody(m, *s, b);
  BodyRunState& body = s->bodies[b];
  try {
    body.world_id = ws->world->AddBody(MakeBodyModel(m.scene, spec, m.options));
  } catch (const InputError& e) {
    throw InputError(spec.loc.table, e.what());
  }
  body.now = ws->world->state(body.world_id);
  s->field.dirty = true;
}

void ApplyDueBodyEvents(const Model& m, double t, State* s, Workspace* ws, Recorder* rec) {
  while (s->next_body_event < m.body_events.size() &&
         m.body_events[s->next_body_event].time <= t) {
    ApplyBodyEvent(m, m.body_events[s->next_body_event++], t, s, ws, rec);
  }
}

}  // namespace shoal::engine
