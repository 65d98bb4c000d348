#pragma once
/// The run's caches and external engines: the Bullet world (which also holds the bodies'
/// dynamic state, mirrored into State after every physics step) and the field solver (its
/// conductivity map, factor or multigrid hierarchy, warm-start fields). Built from the Model
/// (and, for the field, the State's water conductivity); never copied.

#include <memory>

#include "engine/body_world.h"
#include "field/field_solver.h"

namespace shoal::engine {

struct Workspace {
  std::unique_ptr<BodyWorld> world;
  std::unique_ptr<field::FieldSolver> field;
};

}  // namespace shoal::engine
