#pragma once
/// Render's own plain description of what is in the tank (callers convert from the engine's
/// bodies): tank box, bodies with their shapes and poses, electrodes.

#include <array>
#include <string>
#include <vector>

namespace shoal::render {

/// What a body is; decides how it is drawn (AUVs filled, obstacles outlined and hatched).
enum class BodyKind { kAuv, kObstacle };

/// Primitive shape of a body, in the body frame B (centre at the origin).
enum class ShapeKind {
  kBox,       ///< half extents (hx, hy, hz) along B's axes
  kSphere,    ///< radius
  kCylinder,  ///< radius, half_length along B's x axis (flat ends)
  kCapsule,   ///< radius, half_length of the straight part along B's x axis (round ends)
};

/// A rigid body: shape, size [m] and pose (p_W of the centre, rotation R_WB row-major).
struct Body3D {
  std::string name;
  BodyKind kind = BodyKind::kAuv;
  ShapeKind shape = ShapeKind::kBox;
  std::array<double, 3> p_W{0, 0, 0};                  ///< centre in world [m]
  std::array<double, 9> R_WB{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< body -> world rotation, row-major
  std::array<double, 3> half_extents{0.05, 0.05, 0.05};  ///< kBox [m]
  double radius = 0.05;                                  ///< kSphere, kCylinder, kCapsule [m]
  double half_length = 0.1;                              ///< kCylinder, kCapsule [m]
};

/// What an electrode does: drive current into the water or sense the potential there.
enum class ElectrodeRole { kEmitter, kReceiver };

/// An electrode: world position [m], polarity (+1 for E+/R+, -1 for E-/R-), owning device,
/// role (emitters and receivers are drawn differently).
struct Electrode3D {
  std::array<double, 3> p_W{0, 0, 0};
  int sign = +1;
  std::string device;
  ElectrodeRole role = ElectrodeRole::kEmitter;
};

/// The tank: an axis-aligned box [lo, hi] in world coordinates [m], plus its content.
struct Scene3D {
  std::string name;  ///< scene name for titles and metadata
  double time = 0;   ///< simulation time [s]
  std::array<double, 3> tank_lo{0, 0, 0}, tank_hi{1, 0.5, 0.3};
  std::vector<Body3D> bodies;
  std::vector<Electrode3D> electrodes;
};

/// True when the world point p_W lies inside (or on) the body.
bool Contains(const Body3D& body, const std::array<double, 3>& p_W);

/// Throws InputError naming the body when its size is not > 0 or R_WB is not a rotation
/// (|R R^T - I| > 1e-6).
void ValidateBody(const Body3D& body);

}  // namespace shoal::render
