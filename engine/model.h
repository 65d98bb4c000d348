#pragma once
/// The compiled scene: everything about a run that does not change while it runs (MuJoCo's
/// mjModel, Drake's System). CompileModel validates and derives it once; the run then advances
/// a State (engine/state.h) with it, by the step of engine/step.h. Events change the State,
/// never the Model.
///
/// Ports (engine/coupling.h): P = potential-mode emitters, C = current-mode pairs (drive and
/// sense), Q = potential-mode receivers; each device has at most one port of each kind.

#include <string>
#include <vector>

#include "engine/body_world.h"
#include "engine/device_params.h"
#include "engine/run_options.h"
#include "engine/scene_spec.h"
#include "field/grid.h"
#include "field/solver_strategy.h"

namespace shoal::engine {

/// One device of the scene, as the run sees it (its spec: Model::scene.devices[index]).
struct DeviceModel {
  int index = 0;
  bool current = false;  ///< current mode
  bool mirror = false;   ///< mirror role
  int body = -1;         ///< carrying scene body, -1 = fixed in the world
  int p = -1, c = -1, q = -1;  ///< port indices (emitter, current pair, receiver), -1 = none
  DeviceParams initial;  ///< parameters at t = 0 (State::devices[i].params starts here)
};

/// The field problem: grid, solver choice and why.
struct FieldModel {
  field::Grid grid;
  field::SolverStrategyOptions strategy;  ///< with the automatic choice resolved
  field::SolverChoice choice;
};

struct Model {
  SceneSpec scene;     ///< the validated scene, every default filled in
  RunOptions options;  ///< (stop_requested is not used from here: see Simulation)
  WorldModel world;    ///< Bullet world settings
  std::vector<double> bounding_radius;  ///< per scene body [m]
  std::vector<DeviceModel> devices;     ///< per scene device
  std::vector<int> p_dev, c_dev, q_dev;  ///< port -> device index
  std::vector<bool> has_receiver;        ///< per device: a potential-mode receiver
  std::vector<EventSpec> device_events;  ///< device-level events, time order
  std::vector<EventSpec> body_events;    ///< body and tank events, time order
  std::vector<double> map_times;         ///< output.field_map times, sorted [s]
  double sample_period = 0;  ///< current-mode sampling period [s] (+inf without such devices)
  long steps = 0;            ///< physics steps of the run
  FieldModel field;

  int num_devices() const { return static_cast<int>(devices.size()); }
  int num_bodies() const { return static_cast<int>(scene.bodies.size()); }
};

/// Compiles `scene` for a run with `options`. Throws InputError (citing the scene location)
/// for settings that cannot be simulated.
Model CompileModel(const SceneSpec& scene, const RunOptions& options);

/// The field's solver choice for the scene with water conductivity as given (the strategy of
/// field/solver_strategy.h with this scene's load: emitters per update, cells swept by moving
/// bodies).
FieldModel CompileFieldModel(const SceneSpec& scene);

/// p_W in the field's frame: 2D fields are the z = 0 cross-section (depth-averaged).
Eigen::Vector3d ProjectToField(const field::Grid& grid, Eigen::Vector3d p_W);

}  // namespace shoal::engine
