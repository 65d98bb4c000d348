#pragma once
/// Everything of a run that changes as it runs (MuJoCo's mjData, Drake's Context): the time,
/// each device's oscillator, clock and chain state, the bodies' poses and parameters, the
/// coupling links of the last field solves, and the cursor into the event timeline.
///
/// The bodies' dynamic state lives in the Bullet world (engine/workspace.h); State mirrors
/// their poses and velocities after every physics step. Caches (the field solver's factor or
/// hierarchy, Bullet) live in the Workspace, so a State is plain data.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "common/random.h"
#include "engine/body_world.h"
#include "engine/coupling.h"
#include "engine/device_params.h"
#include "engine/hardware_chain.h"
#include "field/electrode.h"
#include "field/shape.h"
#include "oscillators/clock.h"

namespace shoal::engine {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

/// One device's run state.
struct DeviceState {
  DeviceParams params;   ///< current parameters (set events change them)
  DerivedDevice derived; ///< models derived from `params` (k1 may come from calibration)
  std::optional<Receiver> receiver;  ///< receiver chain: filter and noise stream
  Rng jitter_rng{0};

  bool on = false;
  bool mirror_active = true;
  std::optional<osc::Clock> clock;
  int64_t tick_index = 0;
  double next_tick = kNever, pending_read = kNever, pulse_end = kNever, last_tick = -kNever;
  double x = 0, x1 = 0, x2 = 0;  ///< x_n, x_{n-1}, x_{n-2}
  double emitted = 0;       ///< emitted map value (DAC-quantised) of the current tick
  double drive = 0;         ///< [V] across the emitter now
  bool signal_on = false;   ///< the emitter outputs `emitted` now (ideal coupling models)
  std::vector<double> store;  ///< mirror: received values per tick
  int calibrations = 0;
  double mirror_gain = 0;   ///< mirror role: in use

  // Current mode.
  double sample_v = 0, current_i = 0;  ///< [V], [A] at the last sample
  double window_start = 0, sum_v2 = 0, sum_i2 = 0;
  long window_samples = 0;
};

/// One scene body's run state.
struct BodyRunState {
  int world_id = -1;      ///< in the Bullet world, -1 = not in the water
  BodyState now;          ///< pose and velocities after the last physics step
  Pose solved_pose;       ///< pose at the last field solve
  /// Parameters `set` events change, and the pose an `insert_body` event gives.
  bool insulating = true;
  double conductivity = 0.0;  ///< [S/m]
  double buoyancy = 1.0;
  double drag_coefficient = 0.8;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();         ///< [m] initial / inserted
  Eigen::Vector3d orientation_deg = Eigen::Vector3d::Zero();  ///< [deg]
};

/// The field side of the coupling: the last solve and its links.
struct FieldCouplingState {
  double water_conductivity = 0.05;  ///< [S/m] (a `set` event on the tank changes it)
  LinkMatrices prev, next, now;      ///< solve nodes and the links at the current instant
  double solve_time = -kNever;       ///< [s] time of the last solve
  long steps_since_solve = 0;
  bool dirty = true;  ///< geometry or contact changed: re-solve at the next boundary
  std::vector<double> noise_sigma;   ///< per receiver port [V]
  std::vector<field::Shape> shapes;  ///< bodies at the last solve
  std::vector<field::ElectrodePair> emitters;  ///< present emitters at the last solve (P, C)
  std::vector<int> emitter_dev;                ///< their devices
  std::vector<field::ElectrodePair> receivers; ///< present receivers at the last solve (Q, C)
  std::vector<int> receiver_dev;               ///< their devices
  Eigen::MatrixXd R;       ///< [Ohm] receivers x emitters of the last solve
  Eigen::VectorXd self_R;  ///< [Ohm] per emitter of the last solve (contact included)
};

struct State {
  double time = 0;  ///< [s] devices have been processed up to here
  long step = 0;    ///< physics steps taken
  std::vector<DeviceState> devices;
  std::vector<BodyRunState> bodies;
  FieldCouplingState field;
  size_t next_device_event = 0;
  size_t next_body_event = 0;
  size_t next_map = 0;  ///< into Model::map_times
  // Current-mode sampling.
  double next_sample = kNever, sample_origin = 0;
  long sample_count = 0;
  // Port vectors of the last input refresh: drives V_P, V_C, currents I_C, receiver inputs u_Q.
  Eigen::VectorXd v_p, v_c, i_c, u_q;
};

}  // namespace shoal::engine
