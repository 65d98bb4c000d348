#include "render/scalar_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace shoal::render {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Index and weight of the two cell-centre layers around coordinate c on axis with origin o,
// spacing d and n cells. Outside the centre range the value is constant (weight on one layer).
void Bracket(double c, double o, double d, int n, int* k0, int* k1, double* w1) {
  const double s = (c - o) / d - 0.5;  // continuous cell-centre index
  if (s <= 0) {
    *k0 = *k1 = 0;
    *w1 = 0;
  } else if (s >= n - 1) {
    *k0 = *k1 = n - 1;
    *w1 = 0;
  } else {
    *k0 = static_cast<int>(std::floor(s));
    *k1 = *k0 + 1;
    *w1 = s - *k0;
  }
}

}  // namespace

std::string ToString(SliceAxis axis) {
  switch (axis) {
    case SliceAxis::kX:
      return "x";
    case SliceAxis::kY:
      return "y";
    case SliceAxis::kZ:
      return "z";
  }
  return "?";
}

SliceAxis ParseSliceAxis(const std::string& name) {
  if (name == "x") return SliceAxis::kX;
  if (name == "y") return SliceAxis::kY;
  if (name == "z") return SliceAxis::kZ;
  throw InputError("slice axis '" + name + "': unknown; allowed: x, y, z");
}

void ValidateField(const ScalarField2D& f, const std::string& what) {
  if (f.nx < 2 || f.ny < 2) {
    throw InputError(what + ": grid " + std::to_string(f.nx) + "x" + std::to_string(f.ny) +
                     " cells; need at least 2x2");
  }
  if (!(f.dx > 0 && f.dy > 0 && std::isfinite(f.dx) && std::isfinite(f.dy))) {
    throw InputError(what + ": cell size dx = " + Num(f.dx) + ", dy = " + Num(f.dy) +
                     " m; must be > 0");
  }
  if (!(std::isfinite(f.x0) && std::isfinite(f.y0))) {
    throw InputError(what + ": origin (" + Num(f.x0) + ", " + Num(f.y0) + ") is not finite");
  }
  const size_t n = static_cast<size_t>(f.nx) * static_cast<size_t>(f.ny);
  if (f.values.size() != n) {
    throw InputError(what + ": " + std::to_string(f.values.size()) + " values for " +
                     std::to_string(f.nx) + "x" + std::to_string(f.ny) + " = " +
                     std::to_string(n) + " cells");
  }
}

void ValidateField(const ScalarField3D& f, const std::string& what) {
  if (f.nx < 2 || f.ny < 2 || f.nz < 2) {
    throw InputError(what + ": grid " + std::to_string(f.nx) + "x" + std::to_string(f.ny) + "x" +
                     std::to_string(f.nz) + " cells; need at least 2 per axis");
  }
  if (!(f.dx > 0 && f.dy > 0 && f.dz > 0)) {
    throw InputError(what + ": cell size (" + Num(f.dx) + ", " + Num(f.dy) + ", " + Num(f.dz) +
                     ") m; must be > 0");
  }
  const size_t n = static_cast<size_t>(f.nx) * static_cast<size_t>(f.ny) * static_cast<size_t>(f.nz);
  if (f.values.size() != n) {
    throw InputError(what + ": " + std::to_string(f.values.size()) + " values for " +
                     std::to_string(n) + " cells");
  }
}

ScalarField2D ExtractSlice(const ScalarField3D& f, SliceAxis axis, double c) {
  ValidateField(f, "3D field");
  const int a = static_cast<int>(axis);
  const int n[3] = {f.nx, f.ny, f.nz};
  const double o[3] = {f.x0, f.y0, f.z0};
  const double d[3] = {f.dx, f.dy, f.dz};
  const double lo = o[a], hi = o[a] + n[a] * d[a];
  if (!(c >= lo && c <= hi)) {
    throw InputError("slice " + ToString(axis) + " = " + Num(c) + " m is outside the tank: " +
                     ToString(axis) + " must be in [" + Num(lo) + ", " + Num(hi) + "] m");
  }
  // In-plane axes (u, v) in increasing order of the remaining axes.
  const int u = a == 0 ? 1 : 0;
  const int v = a == 2 ? 1 : 2;
  ScalarField2D s;
  s.nx = n[u];
  s.ny = n[v];
  s.x0 = o[u];
  s.y0 = o[v];
  s.dx = d[u];
  s.dy = d[v];
  s.u_label = ToString(static_cast<SliceAxis>(u));
  s.v_label = ToString(static_cast<SliceAxis>(v));
  s.values.resize(static_cast<size_t>(s.nx) * static_cast<size_t>(s.ny));
  int k0, k1;
  double w1;
  Bracket(c, o[a], d[a], n[a], &k0, &k1, &w1);
  auto index = [&](int iu, int iv, int ia) {
    int ijk[3];
    ijk[u] = iu;
    ijk[v] = iv;
    ijk[a] = ia;
    return static_cast<size_t>(ijk[0]) +
           static_cast<size_t>(f.nx) * (static_cast<size_t>(ijk[1]) +
                                        static_cast<size_t>(f.ny) * static_cast<size_t>(ijk[2]));
  };
  for (int j = 0; j < s.ny; ++j) {
    for (int i = 0; i < s.nx; ++i) {
      const double v0 = f.values[index(i, j, k0)];
      const double v1 = f.values[index(i, j, k1)];
      s.at(i, j) = w1 == 0 ? v0 : (1 - w1) * v0 + w1 * v1;
    }
  }
  return s;
}

ScalarField2D Difference(const ScalarField2D& a, const ScalarField2D& b) {
  ValidateField(a, "difference: first field");
  ValidateField(b, "difference: second field");
  if (a.nx != b.nx || a.ny != b.ny || a.x0 != b.x0 || a.y0 != b.y0 || a.dx != b.dx ||
      a.dy != b.dy) {
    throw InputError("difference: the two fields are on different grids (" +
                     std::to_string(a.nx) + "x" + std::to_string(a.ny) + " vs " +
                     std::to_string(b.nx) + "x" + std::to_string(b.ny) +
                     " or different origin/spacing)");
  }
  ScalarField2D r = a;
  for (size_t i = 0; i < r.values.size(); ++i) r.values[i] = a.values[i] - b.values[i];
  return r;
}

VectorField2D NegativeGradient(const ScalarField2D& p) {
  ValidateField(p, "gradient");
  VectorField2D e{p.nx, p.ny, p.x0, p.y0, p.dx, p.dy, {}, {}};
  e.u.resize(p.values.size());
  e.v.resize(p.values.size());
  for (int j = 0; j < p.ny; ++j) {
    for (int i = 0; i < p.nx; ++i) {
      const int il = std::max(i - 1, 0), ir = std::min(i + 1, p.nx - 1);
      const int jl = std::max(j - 1, 0), jr = std::min(j + 1, p.ny - 1);
      const size_t c = static_cast<size_t>(i) + static_cast<size_t>(p.nx) * static_cast<size_t>(j);
      e.u[c] = -(p.at(ir, j) - p.at(il, j)) / ((ir - il) * p.dx);
      e.v[c] = -(p.at(i, jr) - p.at(i, jl)) / ((jr - jl) * p.dy);
    }
  }
  return e;
}

ScalarField2D Magnitude(const VectorField2D& f) {
  ScalarField2D m;
  m.nx = f.nx;
  m.ny = f.ny;
  m.x0 = f.x0;
  m.y0 = f.y0;
  m.dx = f.dx;
  m.dy = f.dy;
  m.values.resize(f.u.size());
  for (size_t i = 0; i < f.u.size(); ++i) m.values[i] = std::hypot(f.u[i], f.v[i]);
  return m;
}

}  // namespace shoal::render
