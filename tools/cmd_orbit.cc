// `shoal orbit`: iterate any of the paper's models (single map, network with per-dipole or
// matrix gains, neighbour coupling, delayed feedback, electrical mirror) and write the time
// series as CSV: step,device,x,received (-o), and/or draw x_n of every device in its own lane
// as a PNG (--png; render/time_series_plot.h, dense orbits as min/max envelopes).
//
// `received` is the input from outside the device that acted in step n:
//   received^i_n = x^i_{n+1} - f(x^i_n) - k3 x^i_{n-1} - k4 x^i_{n-2}
// i.e. the coupling term (sum_j g^j x^j_n, G x_n or k2 x^{i+1}_n) plus the mirror term, exactly
// as the device saw it in any update order (with x_{-1} = x_{-2} = x_0).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/random.h"
#include "oscillators/map.h"
#include "oscillators/network.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/time_series_plot.h"
#include "tools/command_registry.h"
#include "tools/paper_network_options.h"

namespace {

// Output rows (steps x devices) beyond which a CSV is unreasonable (~1 GB).
constexpr double kMaxRows = 2e7;

struct OrbitArgs {
  shoal::tools::NetworkArgs net;
  int64_t steps = 100;
  std::vector<double> x0;
  double x0_lo = 0.0;
  double x0_hi = 0.1;
  bool random_x0 = false;  // set when --x0-lo or --x0-hi is given
  uint64_t seed = 1;
  std::string output;
  std::string png;
  int png_width = 1024;
  int png_height = 768;
};

Eigen::VectorXd InitialConditions(const OrbitArgs& a, int m) {
  Eigen::VectorXd x0(m);
  if (a.random_x0) {
    if (!a.x0.empty()) throw shoal::InputError("--x0 and --x0-lo/--x0-hi are exclusive");
    shoal::tools::RequireFinite("x0-lo", a.x0_lo);
    shoal::tools::RequireFinite("x0-hi", a.x0_hi);
    if (a.x0_lo > a.x0_hi) {
      throw shoal::InputError(
          fmt::format("--x0-lo = {}; must be <= --x0-hi = {}", a.x0_lo, a.x0_hi));
    }
    for (int i = 0; i < m; ++i) {
      shoal::Rng rng(shoal::StreamSeed(a.seed, {static_cast<uint64_t>(i)}));
      x0[i] = rng.Uniform(a.x0_lo, a.x0_hi);
    }
    return x0;
  }
  const std::vector<double> given = a.x0.empty() ? std::vector<double>{0.1} : a.x0;
  for (size_t i = 0; i < given.size(); ++i) {
    if (!std::isfinite(given[i])) {
      throw shoal::InputError(
          fmt::format("--x0 value {} = {}; must be a finite number", i + 1, given[i]));
    }
  }
  if (given.size() == 1) {
    x0.setConstant(given[0]);
  } else if (given.size() == static_cast<size_t>(m)) {
    for (int i = 0; i < m; ++i) x0[i] = given[static_cast<size_t>(i)];
  } else {
    throw shoal::InputError(
        fmt::format("--x0 has {} values; must have 1 or --m = {} values", given.size(), m));
  }
  return x0;
}

int RunOrbit(const OrbitArgs& a) {
  namespace osc = shoal::osc;
  const osc::NetworkSpec spec = shoal::tools::BuildNetworkSpec(a.net);
  if (a.steps < 1 || a.steps > 100000000) {
    throw shoal::InputError(fmt::format("--steps = {}; must be in [1, 100000000]", a.steps));
  }
  const int m = spec.num_devices;
  if (static_cast<double>(a.steps + 1) * m > kMaxRows) {
    throw shoal::InputError(fmt::format(
        "--steps = {} with --m = {} gives {} CSV rows; (steps + 1) * m must be <= {:.0f}", a.steps,
        m, static_cast<double>(a.steps + 1) * m, kMaxRows));
  }
  if (a.output.empty() && a.png.empty()) {
    throw shoal::InputError("give -o/--output (CSV file) and/or --png (PNG file)");
  }
  shoal::render::TimeSeriesPlotOptions plot;
  plot.frame.width = a.png_width;
  plot.frame.height = a.png_height;
  if (!a.png.empty()) {
    try {
      shoal::render::ValidatePlotFrame(plot.frame);
    } catch (const shoal::InputError& e) {
      throw shoal::InputError(fmt::format("--png-width x --png-height: {}", e.what()));
    }
  }
  const osc::NetworkModel model(spec);
  const Eigen::VectorXd x0 = InitialConditions(a, m);

  // One step beyond the last written row so that every row has its received term.
  const osc::Trajectory t = osc::Simulate(model, osc::MakeInitialState(model, x0), a.steps + 1);
  const Eigen::Index rows = std::min<Eigen::Index>(t.x.rows() - 1, a.steps + 1);

  if (!a.output.empty()) {
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "step,device,x,received\n");
    for (Eigen::Index n = 0; n < rows; ++n) {
      for (int i = 0; i < m; ++i) {
        const double x = t.x(n, i);
        const double x1 = n >= 1 ? t.x(n - 1, i) : x0[i];
        const double x2 = n >= 2 ? t.x(n - 2, i) : x0[i];
        const double local = osc::EvalMap(spec.map, model.alpha(i), x) + spec.k3 * x1 + spec.k4 * x2;
        fmt::format_to(std::back_inserter(out), "{},{},{:.17g},{:.17g}\n", n, i, x,
                       t.x(n + 1, i) - local);
      }
    }
    shoal::WriteFileAtomic(a.output, std::string_view(out.data(), out.size()));
  }
  if (!a.png.empty()) {
    // x_n against the step, one lane per device (as the CSV's device index), shared scale.
    std::vector<shoal::render::TimeSeries> lanes(static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) {
      auto& lane = lanes[static_cast<size_t>(i)];
      lane.label = fmt::format("device {}", i);
      lane.t.resize(static_cast<size_t>(rows));
      lane.y.resize(static_cast<size_t>(rows));
      for (Eigen::Index n = 0; n < rows; ++n) {
        lane.t[static_cast<size_t>(n)] = static_cast<double>(n);
        lane.y[static_cast<size_t>(n)] = t.x(n, i);
      }
    }
    plot.frame.title = fmt::format("Orbit of {} device{} ({} map, α = {:g}, coupling {})", m,
                                   m == 1 ? "" : "s", a.net.map, a.net.alpha, a.net.coupling);
    plot.frame.subtitle = fmt::format("steps 0..{}{}", rows - 1,
                                      t.outcome.ok() ? "" : " (diverged after the last)");
    plot.quantity = "x";
    plot.unit = "map units";
    plot.time_label = "step n";
    shoal::render::Renderer renderer;
    shoal::render::WritePng(a.png, shoal::render::RenderTimeSeriesPlot(renderer, lanes, {}, plot),
                            shoal::render::MakePngMetadata("orbit", static_cast<double>(rows - 1), "x"));
  }
  const std::string written = a.output.empty() ? a.png
                              : a.png.empty()  ? a.output
                                               : a.output + " and " + a.png;
  if (!t.outcome.ok()) {
    throw shoal::NumericalError(fmt::format(
        "orbit diverged (|x| > {:g}) at step {}; {} hold steps 0..{} only. Choose parameters "
        "or initial conditions inside the bounded region",
        spec.divergence_threshold, t.outcome.diverged_step, written, rows - 1));
  }
  std::fprintf(stderr, "wrote %s: %lld steps x %d devices\n", written.c_str(),
               static_cast<long long>(rows), m);
  return 0;
}

static shoal::tools::CommandRegistrar reg(
    "orbit",
    "Iterate a map or network and write the time series (step,device,x,received) as CSV",
    [](CLI::App& sub) {
      auto a = std::make_shared<OrbitArgs>();
      shoal::tools::AddNetworkOptions(sub, a->net);
      sub.add_option("--steps", a->steps, "Number of steps [1, 1e8]")->capture_default_str();
      sub.add_option("--x0", a->x0, "Initial condition: one value for all devices, or m values")
          ->delimiter(',');
      auto* lo = sub.add_option("--x0-lo", a->x0_lo, "Random initial conditions U[lo, hi)");
      auto* hi = sub.add_option("--x0-hi", a->x0_hi, "Random initial conditions U[lo, hi)");
      sub.add_option("--seed", a->seed, "Seed of random initial conditions")->capture_default_str();
      sub.add_option("-o,--output", a->output,
                     "CSV file \"step,device,x,received\" to write (give it, --png, or both)");
      sub.add_option("--png", a->png,
                     "PNG file: x_n of every device in its own lane against the step (dense "
                     "orbits as their min/max envelope per pixel column; give it, -o, or both)");
      sub.add_option("--png-width", a->png_width, "PNG width [px]")->capture_default_str();
      sub.add_option("--png-height", a->png_height, "PNG height [px]")->capture_default_str();
      return [a, lo, hi]() {
        a->random_x0 = lo->count() > 0 || hi->count() > 0;
        return RunOrbit(*a);
      };
    });

}  // namespace
