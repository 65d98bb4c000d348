#include "engine/coupling.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace shoal::engine {

LinkMatrices ZeroLinks(int nq, int np, int nc) {
  LinkMatrices l;
  l.a_qp = Eigen::MatrixXd::Zero(nq, np);
  l.b_cp = Eigen::MatrixXd::Zero(nc, np);
  l.y_cc = Eigen::MatrixXd::Zero(nc, nc);
  l.r_qc = Eigen::MatrixXd::Zero(nq, nc);
  l.self_p = Eigen::VectorXd::Zero(np);
  l.self_c = Eigen::VectorXd::Zero(nc);
  return l;
}

LinkMatrices MakeLinks(const Eigen::MatrixXd& r,
                       const Eigen::VectorXd& self,
                       const std::vector<int>& q,
                       const std::vector<int>& p,
                       const std::vector<int>& c,
                       int nq,
                       int np,
                       int nc,
                       double time) {
  const int pq = static_cast<int>(q.size()), pp = static_cast<int>(p.size()),
            pc = static_cast<int>(c.size());
  SHOAL_CHECK(r.rows() == pq + pc && r.cols() == pp + pc && self.size() == pp + pc)
      << r.rows() << "x" << r.cols() << " " << self.size();
  for (int e = 0; e < pp + pc; ++e) {
    if (!(self[e] > 0) || !std::isfinite(self[e])) {
      std::ostringstream os;
      os << "self-resistance of emitting pair " << e << " is " << self[e]
         << " Ohm at t = " << time << " s; check the electrodes' positions and radius";
      throw NumericalError(os.str());
    }
  }
  LinkMatrices l = ZeroLinks(nq, np, nc);
  l.time = time;
  for (int a = 0; a < pp; ++a) {
    l.self_p[p[a]] = self[a];
    for (int b = 0; b < pq; ++b) l.a_qp(q[b], p[a]) = r(b, a) / self[a];
    for (int b = 0; b < pc; ++b) l.b_cp(c[b], p[a]) = r(pq + b, a) / self[a];
  }
  if (pc > 0) {
    Eigen::MatrixXd rcc = r.bottomRightCorner(pc, pc);
    for (int k = 0; k < pc; ++k) rcc(k, k) = self[pp + k];
    rcc = 0.5 * (rcc + rcc.transpose()).eval();  // reciprocity holds to round-off; symmetrise
    Eigen::FullPivLU<Eigen::MatrixXd> lu(rcc);
    if (!lu.isInvertible()) {
      std::ostringstream os;
      os << "the current-mode port matrix is singular at t = " << time
         << " s (two pairs share electrodes?)";
      throw NumericalError(os.str());
    }
    const Eigen::MatrixXd y = lu.inverse();
    for (int a = 0; a < pc; ++a) {
      l.self_c[c[a]] = self[pp + a];
      for (int b = 0; b < pc; ++b) l.y_cc(c[b], c[a]) = y(b, a);
      for (int b = 0; b < pq; ++b) l.r_qc(q[b], c[a]) = r(b, pp + a);
    }
  }
  return l;
}

void InterpolateLinks(const LinkMatrices& a, const LinkMatrices& b, double t, LinkMatrices* out) {
  double s = b.time > a.time ? (t - a.time) / (b.time - a.time) : 1.0;
  s = std::clamp(s, 0.0, 1.0);
  out->time = t;
  out->a_qp = (1 - s) * a.a_qp + s * b.a_qp;
  out->b_cp = (1 - s) * a.b_cp + s * b.b_cp;
  out->y_cc = (1 - s) * a.y_cc + s * b.y_cc;
  out->r_qc = (1 - s) * a.r_qc + s * b.r_qc;
  out->self_p = (1 - s) * a.self_p + s * b.self_p;
  out->self_c = (1 - s) * a.self_c + s * b.self_c;
}

Eigen::MatrixXd SmallSignalGains(const LinkMatrices& links, const std::vector<ChainScales>& d) {
  const int m = static_cast<int>(d.size());
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    if (d[i].receiver < 0) continue;
    for (int j = 0; j < m; ++j) {
      if (d[j].emitter < 0) continue;
      g(i, j) = links.a_qp(d[i].receiver, d[j].emitter) * d[i].mean_gain * d[j].volts_per_unit /
                d[i].receive_scale;
    }
  }
  return g;
}

Eigen::VectorXd PerDipoleGains(const Eigen::MatrixXd& g,
                               const std::vector<bool>& has_receiver,
                               PerDipoleReduction reduction) {
  const int m = static_cast<int>(g.rows());
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m);
  for (int j = 0; j < m; ++j) {
    double sum = 0, best = 0;
    int count = 0;
    for (int i = 0; i < m; ++i) {
      if (i == j || !has_receiver[i]) continue;
      sum += g(i, j);
      if (std::abs(g(i, j)) > std::abs(best)) best = g(i, j);
      ++count;
    }
    if (count == 0) continue;
    out[j] = reduction == PerDipoleReduction::kMeanOverReceivers ? sum / count : best;
  }
  return out;
}

}  // namespace shoal::engine
