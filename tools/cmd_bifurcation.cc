// `shoal bifurcation`: orbit diagram of any of the paper's models over one parameter
// (alpha, k2, k3, k4, e, m, gamma, mirror-gain, gain): N values x attempts with random initial
// conditions, a transient, then the kept states of one device, written as CSV "param,x"
// (-o) and/or drawn as a PNG density plot (--png; render/bifurcation_plot.h).
// Diverged attempts are left out (their count goes to stderr). OpenMP-parallel, bitwise
// identical for any thread count (oscillators/bifurcation.h).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "oscillators/bifurcation.h"
#include "oscillators/sweep.h"
#include "render/bifurcation_plot.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "tools/command_registry.h"
#include "tools/paper_network_options.h"

namespace {

// Kept samples beyond which the CSV becomes unreasonable (~2.5 GB).
constexpr double kMaxSamples = 1e8;

struct BifurcationArgs {
  shoal::tools::NetworkArgs net;
  std::string param = "alpha";
  double from = 2.8;
  double to = 4.0;
  int values = 500;
  int attempts = 1;
  double x0_lo = 0.0;
  double x0_hi = 0.1;
  int64_t transient = 1000;
  int keep = 100;
  uint64_t seed = 1;
  int device = 0;
  std::string output;
  std::string png;
  int png_width = 1024;
  int png_height = 768;
};

int RunBifurcation(const BifurcationArgs& a) {
  namespace osc = shoal::osc;
  osc::BifurcationSpec spec;
  spec.base = shoal::tools::BuildNetworkSpec(a.net);
  try {
    spec.parameter = osc::ParseSweepParameter(a.param);
  } catch (const shoal::InputError&) {
    throw shoal::InputError(fmt::format(
        "--param = '{}'; must be one of alpha, k2, k3, k4, e, m, gamma, mirror-gain, gain",
        a.param));
  }
  shoal::tools::RequireFinite("from", a.from);
  shoal::tools::RequireFinite("to", a.to);
  if (a.values < 1 || a.values > 1000000) {
    throw shoal::InputError(fmt::format("--values = {}; must be in [1, 1000000]", a.values));
  }
  if (a.values == 1 && a.from != a.to) {
    throw shoal::InputError(
        fmt::format("--values = 1 with --from = {} != --to = {}; give equal ends or more values",
                    a.from, a.to));
  }
  if (a.attempts < 1 || a.attempts > 1000000) {
    throw shoal::InputError(fmt::format("--attempts = {}; must be in [1, 1000000]", a.attempts));
  }
  shoal::tools::RequireFinite("x0-lo", a.x0_lo);
  shoal::tools::RequireFinite("x0-hi", a.x0_hi);
  if (a.x0_lo > a.x0_hi) {
    throw shoal::InputError(fmt::format("--x0-lo = {}; must be <= --x0-hi = {}", a.x0_lo, a.x0_hi));
  }
  if (a.transient < 0 || a.transient > 1000000000) {
    throw shoal::InputError(fmt::format("--transient = {}; must be in [0, 1e9]", a.transient));
  }
  if (a.keep < 1 || a.keep > 10000000) {
    throw shoal::InputError(fmt::format("--keep = {}; must be in [1, 1e7]", a.keep));
  }
  const double samples = static_cast<double>(a.values) * a.attempts * a.keep;
  if (samples > kMaxSamples) {
    throw shoal::InputError(
        fmt::format("--values x --attempts x --keep = {:.0f} samples; must be <= {:.0f}", samples,
                    kMaxSamples));
  }
  if (a.output.empty() && a.png.empty()) {
    throw shoal::InputError("give -o/--output (CSV file) and/or --png (PNG file)");
  }
  if (!a.png.empty()) {
    shoal::render::PlotFrameOptions frame;
    frame.width = a.png_width;
    frame.height = a.png_height;
    try {
      shoal::render::ValidatePlotFrame(frame);
    } catch (const shoal::InputError& e) {
      throw shoal::InputError(fmt::format("--png-width x --png-height: {}", e.what()));
    }
  }

  // Parameter-specific requirements, with the option that fixes them.
  using P = osc::SweepParameter;
  const auto& base = spec.base;
  auto is_integer = [](double v) { return std::floor(v) == v; };
  if (spec.parameter == P::kK2 && base.coupling != osc::CouplingKind::kNeighbour) {
    throw shoal::InputError("--param = k2 needs --coupling = neighbour (k2 x^{i+1} coupling)");
  }
  if (spec.parameter == P::kE &&
      (base.coupling != osc::CouplingKind::kPerDipole || !base.random_gains)) {
    throw shoal::InputError("--param = e needs --coupling = per-dipole --random-gains");
  }
  if (spec.parameter == P::kGain &&
      (base.coupling != osc::CouplingKind::kPerDipole || base.random_gains)) {
    throw shoal::InputError("--param = gain needs --coupling = per-dipole with explicit --gains");
  }
  if ((spec.parameter == P::kGamma || spec.parameter == P::kMirrorGain) && !base.mirror.enabled) {
    throw shoal::InputError(fmt::format("--param = {} needs --mirror", a.param));
  }
  if (spec.parameter == P::kM) {
    if (!is_integer(a.from) || !is_integer(a.to) || std::min(a.from, a.to) < 1 ||
        std::max(a.from, a.to) > 1000000) {
      throw shoal::InputError(fmt::format(
          "--param = m: --from = {}, --to = {}; must be integers in [1, 1000000]", a.from, a.to));
    }
    if (!base.gains.empty() || !base.mirror.gains.empty() ||
        base.coupling == osc::CouplingKind::kMatrix) {
      throw shoal::InputError(
          "--param = m works with --random-gains, neighbour or no coupling only (explicit "
          "--gains, --mirror-gains and --gain-matrix have a fixed size)");
    }
  }
  if (spec.parameter == P::kGamma &&
      (!is_integer(a.from) || !is_integer(a.to) || std::min(a.from, a.to) < 0)) {
    throw shoal::InputError(fmt::format(
        "--param = gamma: --from = {}, --to = {}; must be integers >= 0", a.from, a.to));
  }
  if (a.device < 0 || (spec.parameter != P::kM && a.device >= base.num_devices) ||
      (spec.parameter == P::kM && a.device >= std::min(a.from, a.to))) {
    throw shoal::InputError(
        fmt::format("--device = {}; must be in [0, m - 1] for every swept network", a.device));
  }
  spec.from = a.from;
  spec.to = a.to;
  spec.num_values = a.values;
  spec.attempts = a.attempts;
  spec.transient = a.transient;
  spec.record = a.keep;
  spec.x0_lo = a.x0_lo;
  spec.x0_hi = a.x0_hi;
  spec.seed = a.seed;
  spec.device = a.device;
  spec.classify = false;
  spec.Validate("bifurcation");

  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "param,x\n");
  std::vector<double> param, state;
  if (!a.png.empty()) {
    param.reserve(static_cast<size_t>(samples));
    state.reserve(static_cast<size_t>(samples));
  }
  int diverged = 0;
  for (int k = 0; k < a.values; ++k) {
    const double v = r.values[static_cast<size_t>(k)];
    for (int at = 0; at < a.attempts; ++at) {
      if (!r.outcome[r.item(k, at)].ok()) {
        ++diverged;
        continue;
      }
      for (int s = 0; s < a.keep; ++s) {
        if (!a.output.empty()) {
          fmt::format_to(std::back_inserter(out), "{:.17g},{:.17g}\n", v, r.sample(k, at, s));
        }
        if (!a.png.empty()) {
          param.push_back(v);
          state.push_back(r.sample(k, at, s));
        }
      }
    }
  }
  if (!a.output.empty()) {
    shoal::WriteFileAtomic(a.output, std::string_view(out.data(), out.size()));
    std::fprintf(stderr, "wrote %s: %d values x %d attempts x %d kept steps; %d attempts diverged\n",
                 a.output.c_str(), a.values, a.attempts, a.keep, diverged);
  }
  if (!a.png.empty()) {
    if (param.empty()) {
      throw shoal::NumericalError(fmt::format(
          "--png {}: every attempt diverged; nothing to draw", a.png));
    }
    shoal::render::BifurcationPlotOptions o;
    o.frame.width = a.png_width;
    o.frame.height = a.png_height;
    o.frame.title = fmt::format("Bifurcation diagram over {}", a.param);
    o.frame.subtitle = fmt::format(
        "device {}, {} values x {} attempts, {} kept after {} transient steps, seed {}", a.device,
        a.values, a.attempts, a.keep, a.transient, a.seed);
    o.parameter_label = a.param;
    o.state_label = "x";
    shoal::render::Renderer renderer;
    const shoal::render::Image img = shoal::render::RenderBifurcationPlot(renderer, param, state, o);
    shoal::render::WritePng(a.png, img, shoal::render::MakePngMetadata("bifurcation", 0.0, "x"));
    std::fprintf(stderr, "wrote %s: %zu points; %d attempts diverged\n", a.png.c_str(),
                 param.size(), diverged);
  }
  return 0;
}

static shoal::tools::CommandRegistrar reg(
    "bifurcation",
    "Orbit diagram over one parameter (alpha, k2, k3, k4, e, m, gamma, ...) as CSV and/or PNG",
    [](CLI::App& sub) {
      auto a = std::make_shared<BifurcationArgs>();
      shoal::tools::AddNetworkOptions(sub, a->net);
      sub.add_option("--param", a->param,
                     "Swept parameter: alpha | k2 | k3 | k4 | e | m | gamma | mirror-gain | gain")
          ->capture_default_str();
      sub.add_option("--from", a->from, "First parameter value")->capture_default_str();
      sub.add_option("--to", a->to, "Last parameter value (inclusive)")->capture_default_str();
      sub.add_option("--values", a->values, "Number of parameter values N [1, 1e6]")
          ->capture_default_str();
      sub.add_option("--attempts", a->attempts, "Random restarts per value [1, 1e6]")
          ->capture_default_str();
      sub.add_option("--x0-lo", a->x0_lo, "Initial conditions U[x0-lo, x0-hi)")
          ->capture_default_str();
      sub.add_option("--x0-hi", a->x0_hi, "Initial conditions U[x0-lo, x0-hi)")
          ->capture_default_str();
      sub.add_option("--transient", a->transient, "Discarded steps [0, 1e9]")
          ->capture_default_str();
      sub.add_option("--keep", a->keep, "Kept steps per attempt [1, 1e7]")->capture_default_str();
      sub.add_option("--seed", a->seed, "Seed (every item seeded from its own indices)")
          ->capture_default_str();
      sub.add_option("--device", a->device, "Recorded device [0, m - 1]")->capture_default_str();
      sub.add_option("-o,--output", a->output,
                     "CSV file \"param,x\" to write (give it, --png, or both)");
      sub.add_option("--png", a->png,
                     "PNG file: the diagram drawn as a point-density plot, x over the parameter "
                     "(give it, -o, or both)");
      sub.add_option("--png-width", a->png_width, "PNG width [px]")->capture_default_str();
      sub.add_option("--png-height", a->png_height, "PNG height [px]")->capture_default_str();
      return [a]() { return RunBifurcation(*a); };
    });

}  // namespace
