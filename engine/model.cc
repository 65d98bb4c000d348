#include "engine/model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/scene_bodies.h"

namespace shoal::engine {

FieldModel CompileFieldModel(const SceneSpec& scene) {
  const FieldSpec& f = scene.field;
  const bool two_d = f.dimension == 2;
  Eigen::Vector3d size = scene.tank.size;
  if (two_d) size.z() = f.water_depth;
  FieldModel fm;
  fm.grid = field::MakeTankGrid(-size / 2, size, f.cell_size, two_d, f.loc.Of("cell_size"));
  // Solver choice: the strategy of field/solver_strategy.h with this scene's load.
  field::SolverStrategyOptions& st = fm.strategy;
  st.kind = f.solver == FieldSolver::kCholmod     ? field::SolverKind::kCholmod
            : f.solver == FieldSolver::kPfmg      ? field::SolverKind::kPfmg
            : f.solver == FieldSolver::kMultigrid ? field::SolverKind::kMultigrid
                                                  : field::SolverKind::kAuto;
  st.pfmg.relative_tolerance = f.tolerance;
  st.multigrid.relative_tolerance = f.tolerance;
  int emitters = 0;
  for (const DeviceSpec& d : scene.devices) emitters += (d.mode == DeviceMode::kCurrent || d.emit);
  st.rhs_per_update = std::max(1, emitters);
  long moving = 0;
  for (const BodySpec& b : scene.bodies) {
    if (b.motion.kind != MotionType::kStatic) {
      // Cells swept per update: the body's surface in cells (2D: its outline).
      const double r = BoundingRadius(b.shape);
      moving += static_cast<long>(two_d ? 2 * M_PI * r / f.cell_size
                                        : 4 * M_PI * r * r / (f.cell_size * f.cell_size)) + 1;
    }
  }
  st.changed_cells_per_update = moving;
  fm.choice = field::ChooseSolver(st, fm.grid.nx, fm.grid.ny, fm.grid.nz);
  return fm;
}

Model CompileModel(const SceneSpec& scene, const RunOptions& options) {
  Model m;
  m.scene = scene;
  m.options = options;
  m.options.stop_requested = nullptr;
  m.world = MakeWorldModel(scene, options);
  for (const BodySpec& b : scene.bodies) m.bounding_radius.push_back(BoundingRadius(b.shape));
  m.field = CompileFieldModel(scene);

  const int n = static_cast<int>(scene.devices.size());
  m.devices.resize(n);
  m.has_receiver.assign(n, false);
  m.sample_period = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const DeviceSpec& spec = scene.devices[i];
    DeviceModel& d = m.devices[i];
    d.index = i;
    d.current = spec.mode == DeviceMode::kCurrent;
    d.mirror = spec.role == DeviceRole::kMirror;
    d.body = spec.body.empty() ? -1 : scene.FindBody(spec.body);
    if (d.current) {
      d.c = static_cast<int>(m.c_dev.size());
      m.c_dev.push_back(i);
      m.sample_period = std::min(m.sample_period, 1.0 / spec.current.sample_rate);
    } else {
      if (spec.emit) {
        d.p = static_cast<int>(m.p_dev.size());
        m.p_dev.push_back(i);
      }
      if (spec.receive) {
        d.q = static_cast<int>(m.q_dev.size());
        m.q_dev.push_back(i);
        m.has_receiver[i] = true;
      }
    }
    d.initial = InitialParams(spec);
    // Derive once here so that unusable values are reported before the run starts.
    (void)DeriveDevice(spec, d.initial, options);
  }
  for (const EventSpec& e : scene.events) {
    const bool body_level = e.action == EventAction::kInsertBody ||
                            e.action == EventAction::kRemoveBody ||
                            (e.action == EventAction::kSet && scene.FindDevice(e.target) < 0);
    (body_level ? m.body_events : m.device_events).push_back(e);
  }
  for (const FieldMapSpec& f : scene.output.field_maps) {
    for (double t : f.times) m.map_times.push_back(t);
  }
  std::sort(m.map_times.begin(), m.map_times.end());
  m.steps = std::max(1L, static_cast<long>(std::llround(scene.simulation.duration /
                                                        scene.simulation.dt)));
  return m;
}

}  // namespace shoal::engine
