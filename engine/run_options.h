#pragma once
/// Settings of a run that the scene format does not (yet) carry, with their defaults. `shoal run`
/// exposes them as command-line options. Everything else comes from the SceneSpec.

#include <atomic>
#include <string>
#include <string_view>

#include "engine/scene_spec.h"

namespace shoal::engine {

/// Parses a `--coupling` value ("hardware" / "matrix" / "per-dipole", as `field.coupling`);
/// throws InputError naming `where`, the value and the allowed names.
CouplingModel ParseCouplingModel(std::string_view name, std::string_view where);
/// Parses a `--reduction` value ("mean" / "max", as `field.reduction`); throws like above.
PerDipoleReduction ParsePerDipoleReduction(std::string_view name, std::string_view where);

/// The coupling model and the per-dipole reduction are scene keys (`field.coupling`,
/// `field.reduction`, see FieldSpec); `shoal run --coupling/--reduction` overrides them by
/// editing the SceneSpec before the Simulation is built.
struct RunOptions {
  /// Receiver noise near a wall relative to `hardware.noise_rms` (which is the mid-tank level):
  /// paper Part 1, peak-to-peak 0.08 V near the wall against 0.03 V mid-tank.
  double wall_noise_factor = 8.0 / 3.0;
  /// Distance from the nearest wall beyond which the mid-tank noise applies [m] (paper: mid-tank
  /// = twice the largest electrode distance, ~15 cm).
  double noise_mid_distance = 0.15;
  /// Longest Bullet substep [s] (each physics step dt is split into equal substeps).
  double physics_substep = 2e-3;
  /// Body speeds above this stop the run as a numerical failure [m/s].
  double max_body_speed = 20.0;
  /// Added-mass coefficients C_a (m_a = C_a rho V) per shape: sphere (exact potential flow
  /// 0.5), slender bodies along their axis (prolate spheroid of aspect ~4: ~0.1) and across it
  /// (2D cylinder: 1.0), boxes (rough 0.5 on every axis). 0 disables added mass.
  double added_mass_sphere = 0.5;
  double added_mass_axial = 0.1;
  double added_mass_transverse = 1.0;
  double added_mass_box = 0.5;
  /// Polled once per physics step; when it becomes true the run stops and is marked
  /// incomplete (SIGINT/SIGTERM handlers set it). May be null.
  const std::atomic<bool>* stop_requested = nullptr;
};

}  // namespace shoal::engine
