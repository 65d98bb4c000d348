#pragma once
/// From transfer resistances to the links between devices.
///
/// Ports: P = potential-mode emitter pairs, C = current-mode pairs (drive and sense),
/// Q = potential-mode receiver pairs. A field solve with emitters P then C and receivers Q then
/// C gives R ((Q + C) x (P + C)) and the emitters' self-resistances (contact included). The
/// link matrices are
///   A_QP = R_QP diag(1 / R_pp)   receiver volts per emitter drive volt        [V/V]
///   B_CP = R_CP diag(1 / R_pp)   open-circuit volts induced at C per volt     [V/V]
///   Y_CC = (R_CC)^-1, R_CC with the self-resistances on its diagonal          [S]
///   R_QC                         receiver volts per ampere in a current port  [Ohm]
/// so that I_C = Y_CC (V_C - B_CP V_P) and u_Q = A_QP V_P + R_QC I_C.
///
/// The small-signal gain g_ij from device j's emitted map value to device i's received map
/// value (hardware chain in its pass band, no saturation/noise/quantisation) is
///   g_ij = A_{q(i) p(j)} * G_i * V_u,j / S_i,
/// with G_i the receiver's mean gain amplifier_gain (gain_positive + gain_negative) / 2,
/// V_u,j the emitter's volts per map unit and S_i the receiver's volts per map unit.

#include <Eigen/Core>
#include <vector>

#include "engine/run_options.h"

namespace shoal::engine {

/// The link matrices at one time (see file comment). Rows/columns of absent ports are zero.
struct LinkMatrices {
  double time = 0.0;     ///< [s]
  Eigen::MatrixXd a_qp;  ///< |Q| x |P|
  Eigen::MatrixXd b_cp;  ///< |C| x |P|
  Eigen::MatrixXd y_cc;  ///< |C| x |C|
  Eigen::MatrixXd r_qc;  ///< |Q| x |C|
  Eigen::VectorXd self_p;  ///< |P| self-resistances [Ohm]
  Eigen::VectorXd self_c;  ///< |C| self-resistances [Ohm]
};

/// Zero links for |Q|, |P|, |C| ports.
LinkMatrices ZeroLinks(int nq, int np, int nc);

/// Builds the links from a transfer solve over the present ports only. `r` is
/// (present Q + present C) x (present P + present C), `self` has one entry per present
/// emitter (P then C); `q`, `p`, `c` give the full-list index of each present port.
/// Throws NumericalError if R_CC is singular or a self-resistance is not positive.
LinkMatrices MakeLinks(const Eigen::MatrixXd& r,
                       const Eigen::VectorXd& self,
                       const std::vector<int>& q,
                       const std::vector<int>& p,
                       const std::vector<int>& c,
                       int nq,
                       int np,
                       int nc,
                       double time);

/// Linear interpolation between a (at a.time) and b (at b.time) at `t`, clamped to [a, b].
void InterpolateLinks(const LinkMatrices& a, const LinkMatrices& b, double t, LinkMatrices* out);

/// Per-device chain scales used by the small-signal gains.
struct ChainScales {
  int emitter = -1;            ///< index into P, or -1
  int receiver = -1;           ///< index into Q, or -1
  double volts_per_unit = 1;   ///< emitter's V_u [V per map unit]
  double receive_scale = 1;    ///< receiver's S [V per map unit]
  double mean_gain = 1;        ///< receiver's G [V/V]
};

/// g (m x m, receiver device x emitter device) from the links (see file comment).
Eigen::MatrixXd SmallSignalGains(const LinkMatrices& links, const std::vector<ChainScales>& devices);

/// Per-dipole gains g^j (paper eq:coupl121) from g: over receivers i != j that have a receiver
/// (`has_receiver[i]`), the mean of g_ij or the g_ij of largest magnitude. 0 when no receiver.
Eigen::VectorXd PerDipoleGains(const Eigen::MatrixXd& g,
                               const std::vector<bool>& has_receiver,
                               PerDipoleReduction reduction);

}  // namespace shoal::engine
