// Links between devices from transfer resistances, against independent field solves.
#include "engine/coupling.h"

#include <gtest/gtest.h>

#include "field/field_solver.h"
#include "field/grid.h"

namespace shoal::engine {
namespace {

field::ElectrodePair Pair(const std::string& name, Eigen::Vector3d a, Eigen::Vector3d b) {
  field::ElectrodePair p;
  p.name = name;
  p.plus.name = name + "+";
  p.plus.p_W = a;
  p.minus.name = name + "-";
  p.minus.p_W = b;
  p.plus.contact_resistance = p.minus.contact_resistance = 50.0;
  return p;
}

field::FieldSolver Sheet() {
  field::FieldSpec spec;
  spec.grid = field::MakeTankGrid(Eigen::Vector3d(-0.3, -0.15, -0.05),
                                  Eigen::Vector3d(0.6, 0.3, 0.1), 0.01, true);
  spec.water_conductivity = 0.05;
  field::FieldSolver s(spec);
  s.Update({});
  return s;
}

// Two potential-mode devices, A and B, each with an emitter and a separate receiver pair.
struct TwoDevices {
  field::ElectrodePair ea = Pair("EA", {-0.12, 0.02, 0}, {-0.05, 0.02, 0});
  field::ElectrodePair ra = Pair("RA", {-0.12, -0.02, 0}, {-0.05, -0.02, 0});
  field::ElectrodePair eb = Pair("EB", {0.06, 0.03, 0}, {0.11, -0.01, 0});
  field::ElectrodePair rb = Pair("RB", {0.05, -0.04, 0}, {0.12, -0.06, 0});
};

// Reciprocity relative to a separate solve and to the g_ij formula: the gain g_BA rebuilt into
// volts per ampere (g_BA R_AA S_B / (G_B V_uA)) equals the transfer resistance measured the
// other way round, driving B's receiver pair and reading at A's emitter pair.
TEST(Coupling, GainFromAToBMatchesTheReciprocalTransferResistance) {
  field::FieldSolver solver = Sheet();
  TwoDevices d;
  const field::TransferResult fwd = solver.SolveTransfer({d.ea, d.eb}, {d.ra, d.rb});
  const LinkMatrices links = MakeLinks(fwd.R, fwd.self_R, {0, 1}, {0, 1}, {}, 2, 2, 0, 0.0);
  std::vector<ChainScales> scales(2);
  scales[0] = {0, 0, 0.7, 0.9, 12.0};
  scales[1] = {1, 1, 1.3, 0.4, 5.0};
  const Eigen::MatrixXd g = SmallSignalGains(links, scales);
  const field::TransferResult back = solver.SolveTransfer({d.rb}, {d.ea});
  const double r_from_g = g(1, 0) * fwd.self_R[0] * scales[1].receive_scale /
                          (scales[1].mean_gain * scales[0].volts_per_unit);
  // FV reciprocity is exact up to the solver's round-off (direct solve, ~1e-12 relative).
  EXPECT_NEAR(r_from_g, back.R(0, 0), 1e-9 * std::abs(back.R(0, 0)));
  EXPECT_NE(back.R(0, 0), 0.0);
}

TEST(Coupling, CurrentPortsSolveTheMultiPortSystem) {
  field::FieldSolver solver = Sheet();
  TwoDevices d;
  // Two current-mode pairs: I = (R_CC)^-1 V must reproduce V = R_CC I with the full matrix.
  const field::TransferResult t = solver.SolveTransfer({d.ea, d.eb}, {d.ea, d.eb});
  const LinkMatrices links = MakeLinks(t.R, t.self_R, {}, {}, {0, 1}, 0, 0, 2, 0.0);
  Eigen::Matrix2d r = t.R;
  r(0, 0) = t.self_R[0];
  r(1, 1) = t.self_R[1];
  const Eigen::Vector2d v(1.0, -0.5);
  const Eigen::Vector2d i = links.y_cc * v;
  EXPECT_LT((r * i - v).norm(), 1e-9);
  // The mutual term is what makes a dipole's impedance depend on its neighbour.
  EXPECT_GT(std::abs(t.R(0, 1)), 0.0);
}

TEST(Coupling, PerDipoleGainIsTheMeanOrLargestOverOtherReceivers) {
  Eigen::Matrix3d g;
  g << 0.5, 0.02, -0.04,
       0.01, 0.6, 0.03,
       0.03, -0.05, 0.7;
  const std::vector<bool> rx = {true, true, true};
  const Eigen::VectorXd mean = PerDipoleGains(g, rx, PerDipoleReduction::kMeanOverReceivers);
  EXPECT_DOUBLE_EQ(mean[0], (0.01 + 0.03) / 2);
  EXPECT_DOUBLE_EQ(mean[1], (0.02 - 0.05) / 2);
  EXPECT_DOUBLE_EQ(mean[2], (-0.04 + 0.03) / 2);
  const Eigen::VectorXd max = PerDipoleGains(g, rx, PerDipoleReduction::kMaxOverReceivers);
  EXPECT_DOUBLE_EQ(max[1], -0.05);
  // A device without a receiver does not count.
  const Eigen::VectorXd partial = PerDipoleGains(g, {true, false, true}, PerDipoleReduction::kMeanOverReceivers);
  EXPECT_DOUBLE_EQ(partial[0], 0.03);
}

TEST(Coupling, InterpolationIsLinearInTimeBetweenSolves) {
  LinkMatrices a = ZeroLinks(1, 1, 0), b = ZeroLinks(1, 1, 0), out;
  a.time = 1.0;
  b.time = 3.0;
  a.a_qp(0, 0) = 0.2;
  b.a_qp(0, 0) = 0.6;
  InterpolateLinks(a, b, 2.5, &out);
  EXPECT_NEAR(out.a_qp(0, 0), 0.5, 1e-15);
  InterpolateLinks(a, b, 9.0, &out);  // clamped to the later solve
  EXPECT_NEAR(out.a_qp(0, 0), 0.6, 1e-15);
}

}  // namespace
}  // namespace shoal::engine
