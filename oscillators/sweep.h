#pragma once
/// Control parameters that sweeps and bifurcation diagrams vary.
///
/// Each names a NetworkSpec field: kAlpha -> alpha (and clears alpha_per_device); kK2 -> k2
/// (neighbour coupling); kK3 -> k3; kK4 -> k4; kE -> gain_e (random per-dipole gains, also sets
/// random_gains = true); kM -> num_devices (rounded; must be an integer >= 1; resizes
/// nothing else: explicit per-device vectors must match, Validate catches a mismatch); kGamma -> mirror.delay (integer >= 0);
/// kMirrorGain -> mirror.gain; kGain -> g^j = value for all m devices (uniform explicit gains,
/// clears random_gains).

#include <string_view>

#include "oscillators/network.h"

namespace shoal::osc {

/// A sweepable parameter.
enum class SweepParameter { kAlpha, kK2, kK3, kK4, kE, kM, kGamma, kMirrorGain, kGain };

/// "alpha" / "k2" / "k3" / "k4" / "e" / "m" / "gamma" / "mirror-gain" / "gain".
std::string_view ToString(SweepParameter parameter);
/// Inverse of ToString; throws shoal::InputError naming the value and the allowed names.
SweepParameter ParseSweepParameter(std::string_view name);

/// Sets `parameter` of `spec` to `value`. Throws shoal::InputError when the value is not
/// allowed for that parameter (non-integer m or gamma, m < 1, gamma < 0, non-finite).
/// For kM only num_devices changes: use random gains (or kNone/kNeighbour coupling) when
/// sweeping m; explicit per-device vectors of the old size then fail NetworkSpec::Validate.
void SetParameter(NetworkSpec& spec, SweepParameter parameter, double value);

}  // namespace shoal::osc
