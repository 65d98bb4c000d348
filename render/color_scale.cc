#include "render/color_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "render/ticks.h"

namespace shoal::render {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Smallest 1, 2 or 5 x 10^k that is >= v (v > 0).
double RoundUp125(double v) {
  const double d = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * d >= v * (1 - 1e-12)) return m * d;
  }
  return 10 * d;
}
// Largest 1, 2 or 5 x 10^k that is <= v (v > 0).
double RoundDown125(double v) {
  const double d = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * d <= v * (1 + 1e-12)) return m * d;
  }
  return d;
}

}  // namespace

std::string ToString(ScaleKind kind) {
  switch (kind) {
    case ScaleKind::kLinear:
      return "linear";
    case ScaleKind::kSymLog:
      return "symlog";
    case ScaleKind::kLog:
      return "log";
  }
  return "?";
}

ScaleKind ParseScaleKind(std::string_view name) {
  if (name == "linear") return ScaleKind::kLinear;
  if (name == "symlog") return ScaleKind::kSymLog;
  if (name == "log") return ScaleKind::kLog;
  throw InputError("scale '" + std::string(name) + "': unknown; allowed: linear, symlog, log");
}

ColorScale::ColorScale(ScaleKind kind, double vmin, double vmax, double linthresh)
    : kind_(kind), vmin_(vmin), vmax_(vmax), linthresh_(linthresh) {
  if (!(std::isfinite(vmin) && std::isfinite(vmax) && vmin < vmax)) {
    throw InputError("colour scale range [" + Num(vmin) + ", " + Num(vmax) +
                     "]: need finite vmin < vmax");
  }
  if (kind == ScaleKind::kLog && !(vmin > 0)) {
    throw InputError("log colour scale: vmin = " + Num(vmin) + "; must be > 0");
  }
  if (kind == ScaleKind::kSymLog && !(std::isfinite(linthresh) && linthresh > 0)) {
    throw InputError("symlog colour scale: linthresh = " + Num(linthresh) + "; must be > 0");
  }
  s0_ = Forward(vmin_);
  s1_ = Forward(vmax_);
}

double ColorScale::Forward(double v) const {
  switch (kind_) {
    case ScaleKind::kLinear:
      return v;
    case ScaleKind::kSymLog:
      return std::copysign(std::log10(1.0 + std::fabs(v) / linthresh_), v);
    case ScaleKind::kLog:
      return std::log10(std::max(v, vmin_));
  }
  return v;
}

double ColorScale::Backward(double s) const {
  switch (kind_) {
    case ScaleKind::kLinear:
      return s;
    case ScaleKind::kSymLog:
      return std::copysign(linthresh_ * (std::pow(10.0, std::fabs(s)) - 1.0), s);
    case ScaleKind::kLog:
      return std::pow(10.0, s);
  }
  return s;
}

double ColorScale::Normalize(double v) const {
  if (std::isnan(v)) return v;
  // Halves: exact scaling that keeps linear ranges beyond 1.8e308 wide finite.
  const double t = (0.5 * Forward(v) - 0.5 * s0_) / (0.5 * s1_ - 0.5 * s0_);
  return std::clamp(t, 0.0, 1.0);
}

double ColorScale::Value(double t) const { return Backward((1 - t) * s0_ + t * s1_); }

ColorScale ColorScale::Fit(ScaleKind kind, std::span<const double> values, bool symmetric,
                           int decades) {
  if (decades < 1) throw InputError("colour scale decades = " + std::to_string(decades) + "; must be >= 1");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, amax = 0.0, pmax = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    amax = std::max(amax, std::fabs(v));
    if (v > 0) pmax = std::max(pmax, v);
  }
  const bool empty = !(lo <= hi);
  switch (kind) {
    case ScaleKind::kLinear: {
      if (empty) return ColorScale(kind, 0.0, 1.0);
      if (symmetric) {
        if (amax == 0.0) return ColorScale(kind, -1.0, 1.0);
        lo = -amax;
        hi = amax;
      }
      if (lo == hi) return ColorScale(kind, lo - 0.5, hi + 0.5);
      const double step = NiceStep(lo, hi, 5);
      return ColorScale(kind, std::floor(lo / step + 1e-9) * step,
                        std::ceil(hi / step - 1e-9) * step);
    }
    case ScaleKind::kLog: {
      if (!(pmax > 0)) return ColorScale(kind, 1e-3, 1.0);
      const double top = RoundUp125(pmax);
      return ColorScale(kind, RoundDown125(top / std::pow(10.0, decades)), top);
    }
    case ScaleKind::kSymLog: {
      const double m = amax > 0 ? RoundUp125(amax) : 1.0;
      return ColorScale(kind, -m, m, m / std::pow(10.0, decades));
    }
  }
  return ColorScale(ScaleKind::kLinear, 0.0, 1.0);
}

double ColorScale::TickStep(int target) const {
  return kind_ == ScaleKind::kLinear ? NiceStep(vmin_, vmax_, target) : 0.0;
}

std::vector<double> ColorScale::Ticks(int target) const {
  switch (kind_) {
    case ScaleKind::kLinear:
      return LinearTicks(vmin_, vmax_, target);
    case ScaleKind::kLog:
      return LogTicks(vmin_, vmax_);
    case ScaleKind::kSymLog: {
      // 0 and the decades above linthresh on each side, thinned to about `target` ticks.
      std::vector<double> pos;
      const double top = std::max(std::fabs(vmin_), std::fabs(vmax_));
      for (int k = static_cast<int>(std::ceil(std::log10(linthresh_) - 1e-9));
           std::pow(10.0, k) <= top * (1 + 1e-9); ++k) {
        pos.push_back(std::pow(10.0, k));
      }
      const size_t per_side = std::max<size_t>(1, static_cast<size_t>(target) / 2);
      const size_t stride = (pos.size() + per_side - 1) / per_side;
      std::vector<double> ticks;
      for (size_t i = pos.size(); i-- > 0;) {
        if ((pos.size() - 1 - i) % stride == 0 && -pos[i] >= vmin_ * (1 + 1e-9)) ticks.push_back(-pos[i]);
      }
      if (vmin_ <= 0 && vmax_ >= 0) ticks.push_back(0.0);
      for (size_t i = 0; i < pos.size(); ++i) {
        if ((pos.size() - 1 - i) % stride == 0 && pos[i] <= vmax_ * (1 + 1e-9)) ticks.push_back(pos[i]);
      }
      return ticks;
    }
  }
  return {};
}

std::vector<double> ColorScale::IsolineLevels(int target) const {
  std::vector<double> levels;
  auto inside = [&](double v) { return v > vmin_ && v < vmax_; };
  switch (kind_) {
    case ScaleKind::kLinear:
      for (double v : LinearTicks(vmin_, vmax_, target)) {
        if (inside(v)) levels.push_back(v);
      }
      break;
    case ScaleKind::kLog:
      for (double v : LogTicks(vmin_, vmax_, 1000)) {
        if (inside(v)) levels.push_back(v);
      }
      break;
    case ScaleKind::kSymLog: {
      std::vector<double> pos;
      const double top = std::max(std::fabs(vmin_), std::fabs(vmax_));
      for (int k = static_cast<int>(std::floor(std::log10(linthresh_))); std::pow(10.0, k) <= top; ++k) {
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, k);
          if (v >= linthresh_ * (1 - 1e-9) && v < top) pos.push_back(v);
        }
      }
      for (size_t i = pos.size(); i-- > 0;) {
        if (inside(-pos[i])) levels.push_back(-pos[i]);
      }
      if (inside(0.0)) levels.push_back(0.0);
      for (double v : pos) {
        if (inside(v)) levels.push_back(v);
      }
      break;
    }
  }
  return levels;
}

}  // namespace shoal::render
