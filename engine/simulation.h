#pragma once
/// The coupled simulation loop (DESIGN.md "Data flow"). Per physics step of `simulation.dt`:
///   1. Bullet moves the bodies (hydrodynamics, scripted paths, actuation, contacts);
///   2. if any body moved more than `field.resolve_distance` since the last solve (translation
///      plus rotation times its bounding radius), or `field.resolve_every` steps passed, or a
///      body appeared/disappeared or changed conductivity, or a field map is due: the
///      conductivity map is re-rasterised, electrodes are placed (body frame -> world), the
///      field is re-solved (one multi-RHS solve over all emitting pairs) and the transfer
///      resistances R(t) and self-resistances give new link matrices;
///   3. the devices then tick on their own clocks from the previous solve to this one, with the
///      link matrices interpolated linearly in time between the two solves (`field.interpolate`;
///      the bodies' motion does not depend on the devices, so physics may run ahead).
///
/// Link matrices (P = potential emitters, C = current-mode pairs, Q = potential receivers):
///   potential emitter p drives I_p = V_p / R_pp (R_pp: its self-resistance incl. contact;
///   mutual loading R_pq << R_pp neglected); current-mode ports solve
///   (R_CC) I_C = V_C - R_CP I_P (full multi-port system, contact resistance on the diagonal);
///   receiver q sees u_q = sum_p R_qp I_p + sum_c R_qc I_c, which enters its hardware chain
///   (engine/hardware_chain.h) at every change of any drive. Device ticks, ADC reads, pulse
///   ends, events and current-mode samples are processed in time order (ties: events, pulse
///   ends, ticks, reads, samples; then device index).
///
/// Devices (potential mode): at its tick the device writes f(x_n) to the DAC (the pulse
/// starts), after `clock.read_delay` it reads xi^w through its receiver chain and iterates
/// x_{n+1} = f(x_n) + k2 (xi^w - k1 xi^o) + k3 x_{n-1} + k4 x_{n-2} (osc::DeviceUpdate). A
/// mirror switches its emitter off, reads, then emits gain * xi^w[n - delay]. k1 "auto" is
/// found by self-calibration at switch-on: the device runs alone (others silent) through its
/// own chain and the current geometry, and k1 is fitted from xi^w / xi^o (paper Part 2).
///
/// Single-threaded apart from the field solver; results are bitwise identical for any number
/// of OpenMP threads when the field solver is.

#include <memory>

#include "engine/run_observer.h"
#include "engine/run_options.h"
#include "engine/run_result.h"
#include "engine/scene_spec.h"

namespace shoal::engine {

class Simulation {
 public:
  /// Builds the world, the field solver and the devices. Throws InputError for settings that
  /// cannot be simulated (citing the scene location).
  Simulation(const SceneSpec& scene, const RunOptions& options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Runs to `simulation.duration` or until stopped. Numerical failures and input errors found
  /// mid-run do not throw: they end the run with status kFailed and the message in result(),
  /// keeping every recording made so far. `observer` may be null.
  void Run(RunObserver* observer);

  /// The recordings (valid during and after Run).
  const RunResult& result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shoal::engine
