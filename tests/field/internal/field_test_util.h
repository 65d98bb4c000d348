#pragma once
/// Small builders shared by the field tests (no numerics: references live elsewhere).

#include <Eigen/Core>
#include <string>

#include "field/electrode.h"
#include "field/field_solver.h"
#include "field/grid.h"
#include "field/shape.h"

namespace shoal::field::testing {

/// A 3D (or 2D) tank spec with its low corner at the origin.
inline FieldSpec TankSpec(const Eigen::Vector3d& size, double h, double sigma, bool two_d = false) {
  FieldSpec spec;
  spec.grid = MakeTankGrid(Eigen::Vector3d::Zero(), size, h, two_d);
  spec.water_conductivity = sigma;
  return spec;
}

inline Electrode At(const std::string& name, const Eigen::Vector3d& p, double radius = 1e-3) {
  Electrode e;
  e.name = name;
  e.p_W = p;
  e.radius = radius;
  return e;
}

inline ElectrodePair Pair(const std::string& name,
                          const Eigen::Vector3d& plus,
                          const Eigen::Vector3d& minus,
                          double radius = 1e-3) {
  return {name, At(name + "+", plus, radius), At(name + "-", minus, radius)};
}

inline Shape Sphere(const std::string& name, const Eigen::Vector3d& c, double r, double sigma) {
  Shape s;
  s.name = name;
  s.kind = ShapeKind::kSphere;
  s.p_W = c;
  s.radius = r;
  s.conductivity = sigma;
  return s;
}

inline Shape Box(const std::string& name,
                 const Eigen::Vector3d& c,
                 const Eigen::Vector3d& half,
                 double sigma,
                 const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Shape s;
  s.name = name;
  s.kind = ShapeKind::kBox;
  s.p_W = c;
  s.half_extents = half;
  s.conductivity = sigma;
  s.R_WB = R;
  return s;
}

}  // namespace shoal::field::testing
