#include "oscillators/perception/beat_analyzer.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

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
    osc::internal::Fail(where, "zero_pad", fmt::format("{}", zero_pad), "a power of two in [1, 64]");
  }
  osc::internal::CheckIntRange(where, "analysis_every", analysis_every, 1, 1000000000);
  osc::internal::CheckIntRange(where, "max_lines", max_lines, 1, 1000);
  osc::internal::CheckIntRange(where, "harmonics", harmonics, 1, 1000);
  if (!(false_alarm > 0.0 && false_alarm < 1.0)) {
    osc::internal::Fail(where, "false_alarm", fmt::format("{}", false_alarm), "in (0, 1)");
  }
  osc::internal::CheckPositive(where, "min_cycles", min_cycles);
  osc::internal::CheckRange(where, "mean_horizon", mean_horizon, 4.0, 1e9);
}

BeatAnalyzerModel::BeatAnalyzerModel(const BeatAnalyzerSpec& spec)
    : spec_(spec), receiver_((spec.Validate(), spec.receiver)) {
  envelope_interval_ = spec_.block * spec_.receiver.period;
  mean_response_ = UniformLagFactor(receiver_) * PeriodTwoResponse(receiver_, spec_.receiver.read_delay);
}

BeatAnalyzerWorkspace::BeatAnalyzerWorkspace(const BeatAnalyzerModel& model) {
  const size_t n = static_cast<size_t>(model.spec().window);
  fft.resize(n * static_cast<size_t>(model.spec().zero_pad));
  residual.resize(n);
  power.resize(fft.size());
  band.reserve(fft.size());
}

BeatAnalyzerState MakeBeatAnalyzerState(const BeatAnalyzerModel& model) {
  BeatAnalyzerState s;
  s.ring.assign(static_cast<size_t>(model.spec().window), 0.0);
  s.lines.reserve(static_cast<size_t>(model.spec().max_lines));
  return s;
}

namespace {

// The CLEAN analysis of ws.residual (the envelope, oldest first) into `out`.
void Analyze(const BeatAnalyzerModel& model, double d, BeatAnalyzerWorkspace& ws,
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
  out.own_level = mean;
  out.lines.clear();
  out.analysed = true;
  // Band of the search, in padded bins.
  const int k_lo = std::max(1, static_cast<int>(std::ceil(spec.min_cycles / (n * dt) * p * dt)));
  const int k_hi = std::min(p / 2 - 2, static_cast<int>(std::floor(0.9 * 0.5 / dt * p * dt)));
  if (k_hi <= k_lo + 2) return;
  const double independent = static_cast<double>(k_hi - k_lo) / spec.zero_pad;
  std::vector<double> accepted;  // fundamental frequencies already taken
  for (int line = 0; line < spec.max_lines; ++line) {
    // Hann-windowed, zero-padded spectrum of the residual.
    for (int k = 0; k < p; ++k) {
      const double w = k < n ? 0.5 * (1.0 - std::cos(2.0 * M_PI * k / n)) : 0.0;
      ws.fft[static_cast<size_t>(k)] = k < n ? std::complex<double>(w * r[static_cast<size_t>(k)], 0.0) : 0.0;
    }
    internal::Fft(ws.fft);
    for (int k = 0; k < p; ++k) ws.power[static_cast<size_t>(k)] = std::norm(ws.fft[static_cast<size_t>(k)]);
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
      if (best < 0 || ws.power[static_cast<size_t>(k)] > ws.power[static_cast<size_t>(best)]) best = k;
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
    // Least-squares fundamental r ~ a cos(wt) + b sin(wt) over the window.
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
    // r ~ amp sin(wt + phi) with amp sin(phi) = ac, amp cos(phi) = as.
    const double phi = std::atan2(ac, as);
    // Subtract the ideal square wave: odd harmonics amp/h at phase h (wt + phi).
    for (int h = 1; h <= spec.harmonics; h += 2) {
      if (h * f >= 0.5 / dt) break;
      for (int k = 0; k < n; ++k) {
        r[static_cast<size_t>(k)] -= amp / h * std::sin(h * (2.0 * M_PI * f * k * dt + phi));
      }
    }
    accepted.push_back(f);
    BeatLine bl;
    bl.frequency = f;
    bl.offset = 2.0 * f;
    bl.amplitude = amp;
    bl.gain = d > 0 ? M_PI / 4.0 * amp / (d * model.mean_response()) : 0.0;
    out.lines.push_back(bl);
  }
}

}  // namespace

void AnalyzeEnvelope(const BeatAnalyzerModel& model, const std::vector<double>& y, double d,
                     BeatAnalyzerWorkspace& ws, BeatAnalyzerState& out) {
  osc::internal::CheckIntRange("beat_analyzer", "envelope.size()", static_cast<int64_t>(y.size()),
                               model.spec().window, model.spec().window);
  std::copy(y.begin(), y.end(), ws.residual.begin());
  Analyze(model, d, ws, out);
}

void StepBeatAnalyzer(const BeatAnalyzerModel& model, BeatAnalyzerState& s,
                      BeatAnalyzerWorkspace& ws, const DeviceTick& tick) {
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
  if (s.ticks <= 2 * static_cast<int64_t>(spec.mean_horizon) || !std::isfinite(tick.received)) return;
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
