#include "render/marching_squares.h"

#include <cmath>

namespace shoal::render {

std::vector<IsoSegment> Isolines(const ScalarField2D& f, double level) {
  ValidateField(f, "isolines");
  std::vector<IsoSegment> out;
  auto cx = [&](double i) { return f.x0 + (i + 0.5) * f.dx; };
  auto cy = [&](double j) { return f.y0 + (j + 0.5) * f.dy; };
  for (int j = 0; j + 1 < f.ny; ++j) {
    for (int i = 0; i + 1 < f.nx; ++i) {
      // Corners counter-clockwise from lower-left: (i,j) (i+1,j) (i+1,j+1) (i,j+1).
      const double v[4] = {f.at(i, j), f.at(i + 1, j), f.at(i + 1, j + 1), f.at(i, j + 1)};
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
            std::isfinite(v[3]))) {
        continue;
      }
      int code = 0;
      for (int k = 0; k < 4; ++k) code |= (v[k] >= level ? 1 : 0) << k;
      if (code == 0 || code == 15) continue;
      // Crossing point on edge e (edge e joins corner e and corner (e+1)%4).
      auto edge_point = [&](int e) -> std::array<double, 2> {
        static constexpr double kCi[4] = {0, 1, 1, 0}, kCj[4] = {0, 0, 1, 1};
        const int p = e, q = (e + 1) % 4;
        const double t = (level - v[p]) / (v[q] - v[p]);
        return {cx(i + kCi[p] + t * (kCi[q] - kCi[p])), cy(j + kCj[p] + t * (kCj[q] - kCj[p]))};
      };
      // Edges crossed: those whose end corners differ.
      int crossed[4], nc = 0;
      for (int e = 0; e < 4; ++e) {
        if (((code >> e) & 1) != ((code >> ((e + 1) % 4)) & 1)) crossed[nc++] = e;
      }
      if (nc == 2) {
        out.push_back({edge_point(crossed[0]), edge_point(crossed[1])});
      } else {  // saddle (codes 5, 10): pair edges by the centre value
        const bool centre_high = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
        const bool c0_high = (code & 1) != 0;
        if (centre_high == c0_high) {
          // corner 0's region connects through the centre: cut off corners 1 and 3
          out.push_back({edge_point(0), edge_point(1)});
          out.push_back({edge_point(2), edge_point(3)});
        } else {
          out.push_back({edge_point(3), edge_point(0)});
          out.push_back({edge_point(1), edge_point(2)});
        }
      }
    }
  }
  return out;
}

}  // namespace shoal::render
