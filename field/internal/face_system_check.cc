#include "field/internal/face_system_check.h"

#include <sstream>

#include "common/error.h"

namespace shoal::field::internal {

void CheckFaceSystem(const FaceSystem& s) {
  if (s.nx < 1 || s.ny < 1 || s.nz < 1) {
    std::ostringstream m;
    m << "field grid " << s.nx << "x" << s.ny << "x" << s.nz << ": every axis needs >= 1 cell";
    throw InputError(m.str());
  }
  const long n = long{s.nx} * s.ny * s.nz;
  const bool three_d = s.nz > 1;
  if (static_cast<long>(s.active.size()) != n ||
      static_cast<long>(s.gx.size()) != long{s.nx + 1} * s.ny * s.nz ||
      static_cast<long>(s.gy.size()) != long{s.nx} * (s.ny + 1) * s.nz ||
      static_cast<long>(s.gz.size()) != (three_d ? long{s.nx} * s.ny * (s.nz + 1) : 0L)) {
    throw InputError("FaceSystem: array sizes do not match the grid dimensions");
  }
  if (s.ground_cell < 0 || s.ground_cell >= n || !s.active[s.ground_cell] ||
      !(s.ground_conductance > 0)) {
    std::ostringstream m;
    m << "FaceSystem: ground cell " << s.ground_cell << " with g0 = " << s.ground_conductance
      << " S; must be an active cell with g0 > 0";
    throw InputError(m.str());
  }
}

}  // namespace shoal::field::internal
