#include "oscillators/perception/beat_analyzer.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"
#include "oscillators/perception/internal/fft.h"

namespace shoal::osc::perception {

namespace {
bool PowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }
}  // namespace

void BeatAnalyzerSpec::Validate(std::string_view where) const {
  receiver.Validate(std::string(where) + ".receiver");
  if (block < 2 || block % 2 != 0) {
    osc::internal::Fail(where, "block", fmt::format("{}", block), "an even integer >= 2");
  }
  if (window < 32 || !PowerOfTwo(window)) {
    osc::internal::Fail(where, "window", fmt::format("{}", window), "a power of two >= 32");
  }
  if (!PowerOfTwo(zero_pad) || zero_pad > 64) {
    osc::internal::Fail(where, "zero_pad", fmt::format("{}", zero_pad),
                        "a power of two in [1, 64]");
  }
  osc::internal::CheckIntRange(where, "analysis_every", analysis_every, 1, 1000000000);
  osc::internal::CheckIntRange(where, "max_lines", max_lines, 1, 1000);
  if (!(false_alarm > 0.0 && false_alarm < 1.0)) {
    osc::internal::Fail(where, "false_alarm", fmt::format("{}", false_alarm), "in (0, 1)");
  }
  osc::internal::CheckPositive(where, "min_cycles", min_cycles);
  osc::internal::CheckRange(where, "min_relative", min_relative, 0.0, 1.0);
  osc::internal::CheckRange(where, "mean_horizon", mean_horizon, 4.0, 1e9);
}

BeatAnalyzerModel::BeatAnalyzerModel(const BeatAnalyzerSpec& spec)
    : spec_(spec), receiver_((spec.Validate(), spec.receiver)) {
  envelope_interval_ = spec_.block * spec_.receiver.period;
  mean_response_ =
      UniformLagFactor(receiver_) * PeriodTwoResponse(receiver_, spec_.receiver.read_delay);
  // Droop over a slip: the response at lag u T relative to its mean, tabulated.
  droop_.resize(kDroopPoints + 1);
  for (int k = 0; k <= kDroopPoints; ++k) {
    const double lag = std::min(k, kDroopPoints - 1) * spec_.receiver.period / kDroopPoints;
    droop_[static_cast<size_t>(k)] = PeriodTwoResponse(receiver_, lag) / mean_response_;
  }
}

double BeatAnalyzerModel::Droop(double u) const {
  const double x = std::clamp(u, 0.0, 1.0) * kDroopPoints;
  const int k = std::min(kDroopPoints - 1, static_cast<int>(x));
  const double t = x - k;
  return (1.0 - t) * droop_[static_cast<size_t>(k)] + t * droop_[static_cast<size_t>(k + 1)];
}

BeatAnalyzerWorkspace::BeatAnalyzerWorkspace(const BeatAnalyzerModel& model) {
  const size_t n = static_cast<size_t>(model.spec().window);
  fft.resize(n * static_cast<size_t>(model.spec().zero_pad));
  residual.resize(n);
  power.resize(fft.size());
  band.reserve(fft.size());
  tmpl.resize(n);
  centred.resize(n);
  templates.resize(static_cast<Eigen::Index>(n), model.spec().max_lines);
  template_mean.resize(static_cast<size_t>(model.spec().max_lines));
}

BeatAnalyzerState MakeBeatAnalyzerState(const BeatAnalyzerModel& model) {
  BeatAnalyzerState s;
  s.ring.assign(static_cast<size_t>(model.spec().window), 0.0);
  s.lines.reserve(static_cast<size_t>(model.spec().max_lines));
  return s;
}

namespace {

// Envelope template of one partner: per envelope sample, the mean over its block of the
// relative parity sign(sin theta) times the droop rho(lag) / mean, theta = 2 pi f t + phase,
// the lag growing from 0 to T over each half cycle for a faster partner (its ticks move
// ahead of the read) and falling from T to 0 for a slower one. In half-cycles q = theta/pi
// a block spans less than one half-cycle (f below the envelope Nyquist), so it holds at most
// one flip: each part is weighted by its length at the droop of its midpoint (the droop is
// smooth: an exponential over the lag).
void Template(
    const BeatAnalyzerModel& model, double f, double phase, bool faster, std::vector<double>& out) {
  const BeatAnalyzerSpec& spec = model.spec();
  const double dt = model.envelope_interval();
  const double dq = 2.0 * f * dt;  // half-cycles per block (< 1)
  auto part = [&](double q_lo, double q_hi) {
    const double fl = std::floor(0.5 * (q_lo + q_hi));
    const double u = 0.5 * (q_lo + q_hi) - fl;
    const double sq = std::fmod(fl, 2.0) == 0.0 ? 1.0 : -1.0;
    return (q_hi - q_lo) * sq * model.Droop(faster ? u : 1.0 - u);
  };
  for (int k = 0; k < spec.window; ++k) {
    const double q0 = 2.0 * f * k * dt + phase / M_PI;
    const double q1 = q0 + dq;
    const double flip = std::floor(q0) + 1.0;
    const double sum = flip < q1 ? part(q0, flip) + part(flip, q1) : part(q0, q1);
    out[static_cast<size_t>(k)] = sum / dq;
  }
}

struct TemplateFit {
  double f = 0, phase = 0, d = 0, energy = -1;
  bool faster = true;
};

TemplateFit Evaluate(const BeatAnalyzerModel& model,
                     const std::vector<double>& r,
                     double f,
                     double phase,
                     bool faster,
                     BeatAnalyzerWorkspace& ws) {
  Template(model, f, phase, faster, ws.tmpl);
  // Centred: the window's mean belongs to the own level, not to the line (a window holds a
  // non-integer number of cycles).
  double mean = 0;
  for (double v : ws.tmpl) mean += v;
  mean /= static_cast<double>(ws.tmpl.size());
  double rs = 0, ss = 0;
  for (size_t k = 0; k < r.size(); ++k) {
    const double s = ws.tmpl[k] - mean;
    rs += r[k] * s;
    ss += s * s;
  }
  TemplateFit t;
  t.f = f;
  t.phase = phase;
  t.faster = faster;
  t.d = ss > 0 ? rs / ss : 0.0;
  t.energy = ss > 0 ? rs * rs / ss : 0.0;
  return t;
}

// Coordinate search from (f0, phase0): steps of a quarter bin and 0.3 rad, halved when no
// move improves, until the phase step is below 1e-3 rad (<= ~60 evaluations).
TemplateFit FitTemplate(const BeatAnalyzerModel& model,
                        const std::vector<double>& r,
                        double f0,
                        double phase0,
                        bool faster,
                        BeatAnalyzerWorkspace& ws) {
  const double bin = 1.0 / (model.spec().window * model.envelope_interval());
  TemplateFit best = Evaluate(model, r, f0, phase0, faster, ws);
  double df = 0.25 * bin, dp = 0.3;
  for (int it = 0; it < 200 && dp > 1e-3; ++it) {
    bool moved = false;
    for (const auto& [sf, sp] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
      const double f = best.f + sf * df;
      if (std::abs(f - f0) > bin) continue;  // stay within a bin of the spectral peak
      const TemplateFit t = Evaluate(model, r, f, best.phase + sp * dp, faster, ws);
      if (t.energy > best.energy) {
        best = t;
        moved = true;
      }
    }
    if (!moved) {
      df *= 0.5;
      dp *= 0.5;
    }
  }
  return best;
}

// The CLEAN analysis of ws.residual (the envelope, oldest first) into `out`.
void Analyze(const BeatAnalyzerModel& model,
             double d,
             BeatAnalyzerWorkspace& ws,
             BeatAnalyzerState& out) {
  const BeatAnalyzerSpec& spec = model.spec();
  const int n = spec.window;
  const int p = n * spec.zero_pad;
  const double dt = model.envelope_interval();
  std::vector<double>& r = ws.residual;
  double mean = 0.0;
  for (double v : r) mean += v;
  mean /= n;
  for (double& v : r) v -= mean;
  ws.centred = r;  // the centred envelope, kept for the joint amplitude fit
  out.own_level = mean;
  out.lines.clear();
  out.analysed = true;
  // Band of the search, in padded bins.
  const int k_lo = std::max(1, static_cast<int>(std::ceil(spec.min_cycles / (n * dt) * p * dt)));
  const int k_hi = std::min(p / 2 - 2, static_cast<int>(std::floor(0.9 * 0.5 / dt * p * dt)));
  if (k_hi <= k_lo + 2) return;
  const double independent = static_cast<double>(k_hi - k_lo) / spec.zero_pad;
  std::vector<double> accepted;    // fundamental frequencies already taken
  std::vector<double> accepted_d;  // their square amplitudes (first = strongest)
  for (int line = 0; line < spec.max_lines; ++line) {
    // Hann-windowed, zero-padded spectrum of the residual.
    for (int k = 0; k < p; ++k) {
      const double w = k < n ? 0.5 * (1.0 - std::cos(2.0 * M_PI * k / n)) : 0.0;
      ws.fft[static_cast<size_t>(k)] =
          k < n ? std::complex<double>(w * r[static_cast<size_t>(k)], 0.0) : 0.0;
    }
    internal::Fft(ws.fft);
    for (int k = 0; k < p; ++k)
      ws.power[static_cast<size_t>(k)] = std::norm(ws.fft[static_cast<size_t>(k)]);
    // Noise level: the median over the band of the padded periodogram (robust to lines).
    std::vector<double>& band = ws.band;
    band.assign(ws.power.begin() + k_lo, ws.power.begin() + k_hi + 1);  // no reallocation
    std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
    const double noise = band[band.size() / 2] / std::log(2.0);
    if (line == 0) out.noise_floor = noise;
    const double threshold = noise * std::log(independent / spec.false_alarm);
    // Strongest peak not at an accepted fundamental.
    int best = -1;
    for (int k = k_lo; k <= k_hi; ++k) {
      const double f = k / (p * dt);
      bool taken = false;
      for (double fa : accepted) taken = taken || std::abs(f - fa) < 1.0 / (n * dt);
      if (taken) continue;
      if (best < 0 || ws.power[static_cast<size_t>(k)] > ws.power[static_cast<size_t>(best)])
        best = k;
    }
    if (best < 0 || ws.power[static_cast<size_t>(best)] < threshold) break;
    // Parabolic interpolation of log power around the peak (Hann: near-Gaussian main lobe).
    double shift = 0.0;
    if (best > k_lo && best < k_hi) {
      const double a = std::log(ws.power[static_cast<size_t>(best - 1)] + 1e-300);
      const double b = std::log(ws.power[static_cast<size_t>(best)] + 1e-300);
      const double c = std::log(ws.power[static_cast<size_t>(best + 1)] + 1e-300);
      const double den = a - 2.0 * b + c;
      if (den < 0) shift = std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
    }
    const double f = (best + shift) / (p * dt);
    // Least-squares fundamental r ~ a cos(wt) + b sin(wt) over the window: the start phase.
    double cc = 0, ss = 0, cs = 0, rc = 0, rs = 0;
    for (int k = 0; k < n; ++k) {
      const double th = 2.0 * M_PI * f * k * dt;
      const double co = std::cos(th), si = std::sin(th);
      cc += co * co;
      ss += si * si;
      cs += co * si;
      rc += r[static_cast<size_t>(k)] * co;
      rs += r[static_cast<size_t>(k)] * si;
    }
    const double det = cc * ss - cs * cs;
    if (!(det > 0)) break;
    const double ac = (rc * ss - rs * cs) / det;
    const double as = (rs * cc - rc * cs) / det;
    const double amp = std::hypot(ac, as);
    // r ~ amp sin(wt + phi) with amp sin(phi) = ac, amp cos(phi) = as; the block average
    // delays the fundamental by half a block.
    const double phi = std::atan2(ac, as) - M_PI * f * dt;
    // Fit the partner's envelope template (square wave times the high-pass droop over each
    // slip, for a faster and for a slower partner) by maximising the explained energy
    // <r,s>^2/<s,s> over frequency and phase (coordinate search), D by least squares.
    TemplateFit fit[2];
    for (int dir = 0; dir < 2; ++dir) fit[dir] = FitTemplate(model, r, f, phi, dir == 0, ws);
    const TemplateFit& best_fit = fit[0].energy >= fit[1].energy ? fit[0] : fit[1];
    if (!accepted_d.empty() && std::abs(best_fit.d) < spec.min_relative * accepted_d.front()) break;
    // The search may slide back onto a line already taken (its residue): stop there.
    bool again = false;
    for (double fa : accepted) again = again || std::abs(best_fit.f - fa) < 1.0 / (n * dt);
    if (again) break;
    // Keep the line's centred template; re-fit the amplitudes of all lines jointly on the
    // centred envelope (a new line may sit on an older one's harmonic), and recompute the
    // residual from them.
    const int l = static_cast<int>(out.lines.size());
    Template(model, best_fit.f, best_fit.phase, best_fit.faster, ws.tmpl);
    double tmean = 0;
    for (double v : ws.tmpl) tmean += v;
    tmean /= n;
    ws.template_mean[static_cast<size_t>(l)] = tmean;
    for (int k = 0; k < n; ++k) ws.templates(k, l) = ws.tmpl[static_cast<size_t>(k)] - tmean;
    const auto basis = ws.templates.leftCols(l + 1);
    const Eigen::Map<const Eigen::VectorXd> y(ws.centred.data(), n);
    const Eigen::VectorXd amps = (basis.transpose() * basis).ldlt().solve(basis.transpose() * y);
    Eigen::Map<Eigen::VectorXd>(r.data(), n) = y - basis * amps;
    accepted.push_back(best_fit.f);
    accepted_d.push_back(std::abs(amps[l]));
    for (int j = 0; j < l; ++j) {
      out.lines[static_cast<size_t>(j)].square_amplitude = std::abs(amps[j]);
      out.lines[static_cast<size_t>(j)].gain =
          d > 0 ? std::abs(amps[j]) / (d * model.mean_response()) : 0.0;
      accepted_d[static_cast<size_t>(j)] = std::abs(amps[j]);
    }
    double level = mean;  // mean(y) = L + sum_j D_j mean(s_j)
    for (int j = 0; j <= l; ++j) level -= amps[j] * ws.template_mean[static_cast<size_t>(j)];
    out.own_level = level;
    BeatLine bl;
    bl.frequency = best_fit.f;
    bl.offset = 2.0 * best_fit.f;
    bl.faster = best_fit.faster;
    bl.amplitude = amp;
    bl.square_amplitude = std::abs(amps[l]);
    bl.gain = d > 0 ? bl.square_amplitude / (d * model.mean_response()) : 0.0;
    out.lines.push_back(bl);
  }
}

}  // namespace

void AnalyzeEnvelope(const BeatAnalyzerModel& model,
                     const std::vector<double>& y,
                     double d,
                     BeatAnalyzerWorkspace& ws,
                     BeatAnalyzerState& out) {
  osc::internal::CheckIntRange("beat_analyzer", "envelope.size()", static_cast<int64_t>(y.size()),
                               model.spec().window, model.spec().window);
  std::copy(y.begin(), y.end(), ws.residual.begin());
  Analyze(model, d, ws, out);
}

void StepBeatAnalyzer(const BeatAnalyzerModel& model,
                      BeatAnalyzerState& s,
                      BeatAnalyzerWorkspace& ws,
                      const DeviceTick& tick) {
  const BeatAnalyzerSpec& spec = model.spec();
  ++s.ticks;
  // Own parity from the emission about its running mean.
  const double lambda = 1.0 - 1.0 / spec.mean_horizon;
  s.mean_weight = lambda * s.mean_weight + 1.0;
  s.mean_emitted += (tick.emitted - s.mean_emitted) / s.mean_weight;
  const double dev = tick.emitted - s.mean_emitted;
  s.amp_weight = lambda * s.amp_weight + 1.0;
  s.amp += (std::abs(dev) - s.amp) / s.amp_weight;
  // The first 2 horizons settle the mean (and the high-pass): not accumulated.
  if (s.ticks <= 2 * static_cast<int64_t>(spec.mean_horizon) || !std::isfinite(tick.received))
    return;
  s.block_sum += (dev >= 0 ? 1.0 : -1.0) * tick.received;
  if (++s.block_count < spec.block) return;
  const size_t n = s.ring.size();
  s.ring[static_cast<size_t>(s.envelope_count) % n] = s.block_sum / spec.block;
  ++s.envelope_count;
  s.block_sum = 0.0;
  s.block_count = 0;
  if (s.envelope_count < static_cast<int64_t>(n) ||
      (s.envelope_count - static_cast<int64_t>(n)) % spec.analysis_every != 0) {
    return;
  }
  for (size_t k = 0; k < n; ++k) {
    ws.residual[k] = s.ring[(static_cast<size_t>(s.envelope_count) + k) % n];  // oldest first
  }
  s.analysis_time = tick.time;
  Analyze(model, s.amp, ws, s);
}

}  // namespace shoal::osc::perception
