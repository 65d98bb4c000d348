#pragma once
/// Electrodes and electrode pairs (dipoles).
///
/// An electrode is a point (or small sphere of radius `radius`) at p_W. It injects current
/// into the grid with trilinear (bilinear in 2D) weights on the surrounding cell centres and
/// its potential is read back with the same weights, so the discrete transfer matrix is
/// exactly symmetric (reciprocity). Near a wall the weights are clamped to the wall cells,
/// which is the mirror image of a point on the wall. Weights on cells inside insulators are
/// dropped and the rest renormalised.

#include <Eigen/Core>
#include <string>

#include "common/error.h"

namespace shoal::field {

struct Electrode {
  std::string name;                               ///< for messages
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position, world [m]
  /// Real electrode radius a [m] (> 0). Enters only the self-resistance of a driven pair,
  /// through the sub-grid correction (see field_solver.h).
  double radius = 1e-3;
  double contact_resistance = 0;  ///< electrode-water contact resistance [ohm] (>= 0)
  SourceLocation where;           ///< where it was defined (for messages)
};

/// A dipole: current I leaves the source through `plus` (E+) and returns through `minus`
/// (E-); as a receiver it measures phi(plus) - phi(minus) (R+ minus R-).
struct ElectrodePair {
  std::string name;
  Electrode plus, minus;
};

/// Throws InputError (prefixed by electrode.where) if the radius is not positive and finite,
/// the contact resistance is negative, or the position is not finite.
void ValidateElectrode(const Electrode& electrode);

}  // namespace shoal::field
