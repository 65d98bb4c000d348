#include "engine/step.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/error.h"
#include "engine/device_runtime.h"
#include "engine/event_timeline.h"
#include "engine/field_coupling.h"

namespace shoal::engine {
namespace {

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// Body rows of the state at `t`.
void RecordBodies(const Model& m, double t, State* s, Recorder* rec) {
  std::vector<BodyRow> rows;
  for (int b = 0; b < m.num_bodies(); ++b) {
    const BodyRunState& body = s->bodies[b];
    if (body.world_id < 0) continue;
    rows.push_back({t, b, body.now.pose.p_W, body.now.pose.q_WB, body.now.v_W});
  }
  rec->Bodies(s->step, rows);
}

// Map times in (t_prev, t] are due (t_prev < 0 at Begin takes the times at 0).
bool MapsDue(const Model& m, double t, State* s) {
  bool due = false;
  while (s->next_map < m.map_times.size() && m.map_times[s->next_map] <= t + 1e-12) {
    due = true;
    ++s->next_map;
  }
  return due;
}

}  // namespace

double PhysicsTime(const Model& m, const State& s) {
  return s.step >= m.steps ? m.scene.simulation.duration
                           : static_cast<double>(s.step) * m.scene.simulation.dt;
}

void InitialState(const Model& m, State* s, Workspace* ws, Recorder* rec) {
  *s = State{};
  s->devices = InitialDeviceStates(m);
  s->bodies.resize(m.scene.bodies.size());
  for (int b = 0; b < m.num_bodies(); ++b) {
    const BodySpec& spec = m.scene.bodies[b];
    BodyRunState& body = s->bodies[b];
    body.insulating = spec.insulating;
    body.conductivity = spec.conductivity;
    body.buoyancy = spec.buoyancy;
    body.drag_coefficient = spec.drag_coefficient;
    body.position = spec.position;
    body.orientation_deg = spec.orientation_deg;
  }
  s->field.water_conductivity = m.scene.tank.water_conductivity;
  const int nq = static_cast<int>(m.q_dev.size()), np = static_cast<int>(m.p_dev.size()),
            nc = static_cast<int>(m.c_dev.size());
  s->field.prev = s->field.next = s->field.now = ZeroLinks(nq, np, nc);
  s->field.noise_sigma.assign(m.q_dev.size(), 0.0);
  s->v_p = Eigen::VectorXd::Zero(np);
  s->v_c = Eigen::VectorXd::Zero(nc);
  s->i_c = Eigen::VectorXd::Zero(nc);
  s->u_q = Eigen::VectorXd::Zero(nq);

  ws->world = std::make_unique<BodyWorld>(m.world);
  for (int b = 0; b < m.num_bodies(); ++b) {
    if (m.scene.bodies[b].present) InsertBodyIntoWorld(m, b, s, ws);
  }
  ws->field = MakeFieldSolver(m, s->field.water_conductivity);
  (void)rec;
}

StepReport Begin(const Model& m, State* s, Workspace* ws, Recorder* rec) {
  // First solve; switch on the enabled devices (self-calibration sees the geometry).
  SolveField(m, 0.0, s, ws, rec);
  s->field.prev = s->field.next;
  for (int i = 0; i < m.num_devices(); ++i) {
    if (m.scene.devices[i].enabled) SwitchOn(m, i, 0.0, s, rec);
  }
  RecordBodies(m, 0.0, s, rec);
  // Device actions at t = 0 (first ticks, events at 0), then body events at 0.
  AdvanceDevices(m, 0.0, s, rec);
  ApplyDueBodyEvents(m, 0.0, s, ws, rec);
  StepReport r;
  r.time = 0.0;
  r.map_due = MapsDue(m, 0.0, s);
  return r;
}

StepReport Step(const Model& m, State* s, Workspace* ws, Recorder* rec) {
  SHOAL_CHECK(s->step < m.steps) << s->step << " of " << m.steps;
  const double dt = m.scene.simulation.dt;
  const long k = s->step;
  const double t0 = static_cast<double>(k) * dt;
  const bool last = k + 1 == m.steps;
  const double t1 = last ? m.scene.simulation.duration : static_cast<double>(k + 1) * dt;
  ApplyDueBodyEvents(m, t0, s, ws, rec);
  auto tp = std::chrono::steady_clock::now();
  ws->world->Step(t1 - t0);
  for (BodyRunState& body : s->bodies) {
    if (body.world_id >= 0) body.now = ws->world->state(body.world_id);
  }
  RunResult& result = rec->result();
  result.times.physics += Seconds(tp);
  result.max_contacts = std::max(result.max_contacts, ws->world->num_contacts());
  ++result.physics_steps;
  ++s->step;
  ++s->field.steps_since_solve;
  RecordBodies(m, t1, s, rec);
  StepReport r;
  r.time = t1;
  r.map_due = MapsDue(m, t1, s);
  const int every = m.scene.field.resolve_every;
  const bool periodic = every > 0 && s->field.steps_since_solve >= every;
  if (last || r.map_due || periodic || s->field.dirty || GeometryMoved(m, *s)) {
    SolveAndAdvance(m, t1, s, ws, rec);
    r.solved = true;
  }
  result.sim_time = s->time;
  return r;
}

void SolveAndAdvance(const Model& m, double t, State* s, Workspace* ws, Recorder* rec) {
  const bool fresh = s->field.solve_time == t && !s->field.dirty;
  if (!fresh) SolveField(m, t, s, ws, rec);
  AdvanceDevices(m, t, s, rec);
  s->field.prev = s->field.next;
}

void CatchUpDevices(const Model& m, State* s, Recorder* rec) {
  const double t = PhysicsTime(m, *s);
  if (t > s->time) AdvanceDevices(m, t, s, rec);
  rec->result().sim_time = s->time;
}

}  // namespace shoal::engine
