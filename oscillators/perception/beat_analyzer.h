#pragma once
/// The other clocks in the water, from the desynchronisation beats of the received signal
/// (paper Part 3, fig:Desynchro, fig:measurementField; k2 = 0): how many there are, their
/// frequency offsets |f_j - f_i| and their gains g_ij, from the device's own samples.
///
/// With k2 = 0 every device runs its uncoupled period-two orbit on its own clock. Device i
/// reads, at its own ticks, the own path (locked to its own parity) plus each partner j's
/// period-two signal, whose parity relative to the own one flips every time j's tick slips
/// past the read instant, i.e. every 1/|f_j - f_i| seconds. Demodulated by the own parity
/// (multiplied by sign(e_n - mean e)) and averaged over blocks of `block` ticks, the received
/// signal becomes an envelope
///   Y(t) = L + sum_j D_j sq(pi |f_j - f_i| t + phi_j) + noise,   D_j = g_ij d r_j(t),
/// a constant own level L plus one square wave per partner at half its beat frequency
/// (PeriodTwoBeatPeriod of oscillators/clock.h), with d the period-two half-amplitude of the
/// emission and r_j the high-pass response at the partner's lag (receiver_replica.h; its
/// mean over the slip is UniformLagFactor x PeriodTwoResponse(read_delay)).
///
/// Every `analysis_every` envelope samples the last `window` samples (a ring buffer) are
/// analysed: mean removed (-> L), Hann window, FFT zero-padded x`zero_pad`, and lines are
/// taken greedily (CLEAN): the strongest peak above the noise threshold is refined by
/// parabolic interpolation and a least-squares fundamental, then the partner's envelope
/// template (the square wave times the high-pass droop over each slip, block-averaged tick
/// by tick, for a faster and for a slower partner) is fitted in frequency, phase and D
/// (coordinate search on the explained energy), and subtracted with all its harmonics before
/// the next peak is sought. The better of the two droop directions gives the sign of the
/// offset; a line weaker than min_relative of the strongest is not taken. The threshold is set for
/// a false-alarm probability `false_alarm` per analysis over all bins: the periodogram of Gaussian
/// noise is exponential per bin, its median is ln 2 times its mean, so threshold = median / ln 2 x
/// ln(bins / false_alarm). A line at frequency nu gives offset |f_j - f_i| = 2 nu and gain |g_ij| =
/// D / (d r) (the sign of g_ij is not observable: the square wave's phase is arbitrary).
///
/// Resolvable: offsets from 2 min_cycles / (window x block x period) up to 0.9 / (block x
/// period) (envelope Nyquist); lines closer than ~2 bins merge; two partners with the same
/// |offset| (e.g. +0.2 Hz and -0.2 Hz) give one line. k2 != 0 breaks the model (the
/// partners then perturb the own orbit).
/// Cost per tick: ~6 flops; per analysis at most max_lines + 1 FFTs of P = window x zero_pad
/// points (~0.3 Mflop each for P = 2048), <= 2 x 200 x 4 template evaluations of O(window)
/// per line and a max_lines-square least-squares solve; state: the window ring (4 KB for
/// 512 doubles); workspace: P complex + (max_lines + 6) x window doubles.

#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <string_view>
#include <vector>

#include "oscillators/perception/device_tick.h"
#include "oscillators/perception/receiver_replica.h"

namespace shoal::osc::perception {

/// Settings. Plain fields for sweeps.
struct BeatAnalyzerSpec {
  ReceiverReplicaSpec receiver;  ///< the own chain (period, read delay, high-pass)
  int block = 50;                ///< ticks per envelope sample (even, >= 2): 0.1 s at 2 ms
  int window = 512;              ///< envelope samples analysed (power of two, >= 32): 51.2 s
  int zero_pad = 4;              ///< FFT length = window x zero_pad (power of two, >= 1)
  int analysis_every = 64;       ///< envelope samples between analyses (>= 1)
  int max_lines = 8;             ///< lines reported at most (>= 1)
  double false_alarm = 1e-3;     ///< probability of a noise line per analysis, in (0, 1)
  /// A line weaker than this fraction of the strongest is not taken: the fitted template
  /// leaves ~1% of a line (model error) that noise alone would not explain (dynamic range).
  double min_relative = 0.02;
  /// Lowest line frequency = min_cycles / (window duration): that many cycles of the
  /// envelope square wave in the window (> 0).
  double min_cycles = 1.5;
  double mean_horizon = 64.0;  ///< ticks of the own-emission mean for the parity (>= 4)
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "beat_analyzer") const;
};

/// Validated analyser.
class BeatAnalyzerModel {
 public:
  explicit BeatAnalyzerModel(const BeatAnalyzerSpec& spec);
  const BeatAnalyzerSpec& spec() const { return spec_; }
  const ReceiverReplicaModel& receiver() const { return receiver_; }
  /// Envelope sampling interval [s] = block x period.
  double envelope_interval() const { return envelope_interval_; }
  /// Mean high-pass response of a partner over its slip (per unit emission amplitude).
  double mean_response() const { return mean_response_; }
  /// Response at lag u x period (u in [0, 1]) over the mean response (linear in a table).
  double Droop(double u) const;

 private:
  static constexpr int kDroopPoints = 64;
  std::vector<double> droop_;
  BeatAnalyzerSpec spec_;
  ReceiverReplicaModel receiver_;
  double envelope_interval_ = 0.0;
  double mean_response_ = 1.0;
};

/// One other clock.
struct BeatLine {
  double frequency = 0.0;         ///< of the envelope square wave [Hz]
  double offset = 0.0;            ///< |f_j - f_i| = 2 x frequency [Hz]
  double amplitude = 0.0;         ///< fundamental amplitude A of the envelope [map units]
  double square_amplitude = 0.0;  ///< D [map units]
  bool faster = true;             ///< the partner's clock is faster (from the droop's direction)
  double gain = 0.0;              ///< |g_ij| = D / (d r) [map units per map unit]
};

/// State: the parity, the block, the ring buffer and the last analysis.
struct BeatAnalyzerState {
  int64_t ticks = 0;
  double mean_weight = 0.0, mean_emitted = 0.0;  ///< EW mean of the own emission
  double amp_weight = 0.0, amp = 0.0;            ///< EW mean of |e - mean e| (= d)
  double block_sum = 0.0;
  int block_count = 0;
  std::vector<double> ring;  ///< envelope samples, `window` slots
  int64_t envelope_count = 0;
  // Last analysis.
  bool analysed = false;
  double analysis_time = 0.0;   ///< [s]
  double own_level = 0.0;       ///< L [map units]
  double noise_floor = 0.0;     ///< mean noise power per bin of the last analysis
  std::vector<BeatLine> lines;  ///< by decreasing amplitude
};

/// Scratch of the analysis (FFT buffer), sized for the model.
struct BeatAnalyzerWorkspace {
  std::vector<std::complex<double>> fft;
  std::vector<double> residual, power, band, tmpl, centred, template_mean;
  Eigen::MatrixXd templates;  ///< window x max_lines centred line templates
  explicit BeatAnalyzerWorkspace(const BeatAnalyzerModel& model);
};

/// A state sized for the model (the ring buffer is allocated here, never per tick).
BeatAnalyzerState MakeBeatAnalyzerState(const BeatAnalyzerModel& model);

/// Feeds one tick; runs an analysis when one is due.
void StepBeatAnalyzer(const BeatAnalyzerModel& model,
                      BeatAnalyzerState& state,
                      BeatAnalyzerWorkspace& ws,
                      const DeviceTick& tick);

/// Analyses an envelope series y (uniform, interval dt, oldest first) as StepBeatAnalyzer
/// does; `d` is the emission half-amplitude for the gains. Exposed for tests and tools.
void AnalyzeEnvelope(const BeatAnalyzerModel& model,
                     const std::vector<double>& y,
                     double d,
                     BeatAnalyzerWorkspace& ws,
                     BeatAnalyzerState& out);

}  // namespace shoal::osc::perception
