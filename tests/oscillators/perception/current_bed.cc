#include "tests/oscillators/perception/current_bed.h"

#include <Eigen/LU>
#include <cmath>

#include "common/random.h"
#include "field/grid.h"

namespace shoal::testbed {

namespace {
field::FieldSpec SpecOf(const CurrentBedSpec& s) {
  field::FieldSpec f;
  f.grid = field::MakeTankGrid(Eigen::Vector3d(-s.tank.x() / 2, -s.tank.y() / 2, -s.tank.z() / 2),
                               s.tank, s.cell, /*two_d=*/true);
  f.water_conductivity = s.conductivity;
  return f;
}
}  // namespace

CurrentBed::CurrentBed(const CurrentBedSpec& spec) : spec_(spec), solver_(SpecOf(spec)) {}

field::Shape Disc(const Eigen::Vector2d& c, double r) {
  field::Shape s;
  s.name = "disc";
  s.kind = field::ShapeKind::kCylinder;  // axis z: a disc in the 2D sheet
  s.p_W = Eigen::Vector3d(c.x(), c.y(), 0.0);
  s.radius = r;
  s.half_length = 1.0;
  s.conductivity = 0.0;
  return s;
}

Eigen::MatrixXd CurrentBed::Resistance(const std::vector<CurrentPort>& ports,
                                       const std::vector<field::Shape>& obstacles) {
  solver_.Update(obstacles);
  std::vector<field::ElectrodePair> pairs;
  for (size_t k = 0; k < ports.size(); ++k) {
    field::ElectrodePair p;
    p.name = "C" + std::to_string(k);
    for (int side : {1, -1}) {
      field::Electrode& e = side > 0 ? p.plus : p.minus;
      e.name = p.name + (side > 0 ? "+" : "-");
      e.p_W = Eigen::Vector3d(ports[k].centre.x() + side * ports[k].half_length,
                              ports[k].centre.y(), 0.0);
      e.radius = spec_.electrode_radius;
      e.contact_resistance = spec_.contact_resistance;
    }
    pairs.push_back(p);
  }
  const field::TransferResult t = solver_.SolveTransfer(pairs, pairs);
  Eigen::MatrixXd r = t.R;
  for (size_t k = 0; k < ports.size(); ++k) r(k, k) = t.self_R[k];
  return r;
}

void SamplePort(const std::vector<CurrentPort>& ports,
                const Eigen::MatrixXd& r_cc,
                int port,
                double t0,
                int64_t count,
                double rate,
                double noise,
                uint64_t rng_seed,
                const std::function<void(double, double, double)>& sample) {
  const Eigen::MatrixXd y = r_cc.inverse();
  Rng rng(rng_seed);
  const int m = static_cast<int>(ports.size());
  Eigen::VectorXd v(m);
  for (int64_t n = 0; n < count; ++n) {
    const double t = t0 + static_cast<double>(n) / rate;
    for (int k = 0; k < m; ++k) {
      v[k] = ports[k].amplitude * std::sin(2 * M_PI * ports[k].frequency * t + ports[k].phase);
    }
    const double i = y.row(port).dot(v) + noise * rng.Normal();
    sample(t, v[port], i);
  }
}

}  // namespace shoal::testbed
