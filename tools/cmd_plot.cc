// `shoal plot traces.csv -o plot.png`: time-series lanes (one per device) of a traces.csv
// written by `shoal run` (columns time, device, x, emitted, received[, impedance]); with
// --quantity impedance an overlaid impedance-against-time plot (current mode).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/line_plot.h"
#include "render/png_io.h"
#include "render/time_series_plot.h"
#include "tools/command_registry.h"

namespace shoal::tools {
namespace {

struct PlotOptions {
  std::string input;
  std::string output;
  std::string quantity = "x";
  std::string title;
  std::vector<std::string> events;  // "time:label"
  int width = 1024;
  int height = 768;
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double ParseNumber(const std::string& text, const SourceLocation& where, const std::string& column) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw InputError(where, "column '" + column + "': '" + text + "' is not a number");
  }
  return v;
}

// Series per device (in order of first appearance) of column `quantity` against time.
std::vector<render::TimeSeries> ReadTraces(const std::string& path, const std::string& quantity) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot open traces file");
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line)) throw InputError(SourceLocation{path, 1, 0}, "empty file; expected a header");
  const std::vector<std::string> header = SplitCsv(line);
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
    throw InputError(SourceLocation{path, 1, 0},
                     "no column '" + name + "' (header has: " + have + ")");
  };
  const int c_time = column("time"), c_device = column("device"), c_value = column(quantity);
  std::vector<render::TimeSeries> series;
  std::map<std::string, size_t> index;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = SplitCsv(line);
    const SourceLocation where{path, line_no, 0};
    const int need = std::max({c_time, c_device, c_value}) + 1;
    if (static_cast<int>(cells.size()) < need) {
      throw InputError(where, std::to_string(cells.size()) + " columns; the header has " +
                                  std::to_string(header.size()));
    }
    const std::string& device = cells[static_cast<size_t>(c_device)];
    auto it = index.find(device);
    if (it == index.end()) {
      it = index.emplace(device, series.size()).first;
      series.push_back({device, {}, {}});
    }
    render::TimeSeries& s = series[it->second];
    const double t = ParseNumber(cells[static_cast<size_t>(c_time)], where, "time");
    if (!s.t.empty() && t < s.t.back()) {
      throw InputError(where, "device '" + device + "': time " + cells[static_cast<size_t>(c_time)] +
                                  " goes backwards");
    }
    s.t.push_back(t);
    s.y.push_back(ParseNumber(cells[static_cast<size_t>(c_value)], where, quantity));
  }
  if (series.empty()) throw InputError(SourceLocation{path, line_no, 0}, "no data rows");
  return series;
}

std::vector<render::PlotEvent> ParseEvents(const std::vector<std::string>& specs) {
  std::vector<render::PlotEvent> events;
  for (const std::string& e : specs) {
    const size_t colon = e.find(':');
    const SourceLocation where{"--event", 0, 0};
    if (colon == std::string::npos) throw InputError(where, "'" + e + "': expected TIME:LABEL, e.g. 2.0:D2 on");
    events.push_back({ParseNumber(e.substr(0, colon), where, "time"), e.substr(colon + 1)});
  }
  return events;
}

int RunPlot(const PlotOptions& o) {
  static const char* kUnits[][2] = {{"x", ""}, {"emitted", "V"}, {"received", "V"}, {"impedance", "Ω"}};
  std::string unit;
  bool known = false;
  for (const auto& u : kUnits) {
    if (o.quantity == u[0]) {
      unit = u[1];
      known = true;
    }
  }
  if (!known) {
    throw InputError(SourceLocation{"--quantity", 0, 0},
                     "'" + o.quantity + "': unknown; allowed: x, emitted, received, impedance");
  }
  const std::vector<render::TimeSeries> series = ReadTraces(o.input, o.quantity);
  const std::vector<render::PlotEvent> events = ParseEvents(o.events);
  render::Renderer renderer;
  render::Image image;
  const std::string title = o.title.empty() ? o.quantity + " of " + std::to_string(series.size()) + " devices (" + o.input + ")" : o.title;
  if (o.quantity == "impedance") {
    std::vector<render::LineSeries> lines;
    for (const auto& s : series) lines.push_back({s.label, s.t, s.y});
    render::LinePlotOptions lo = render::ImpedancePlotOptions();
    lo.frame = {o.width, o.height, title, ""};
    image = render::RenderLinePlot(renderer, lines, events, lo);
  } else {
    render::TimeSeriesPlotOptions to;
    to.frame = {o.width, o.height, title, ""};
    to.quantity = o.quantity;
    to.unit = unit;
    image = render::RenderTimeSeriesPlot(renderer, series, events, to);
  }
  render::WritePng(o.output, image, render::MakePngMetadata(o.input, series.front().t.back(), o.quantity));
  std::printf("wrote %s (%zu devices, quantity %s)\n", o.output.c_str(), series.size(),
              o.quantity.c_str());
  return 0;
}

CommandRegistrar reg("plot", "Plot traces.csv as time-series lanes (or impedance curves) to PNG",
                     [](CLI::App& sub) -> CommandRun {
                       auto o = std::make_shared<PlotOptions>();
                       sub.add_option("traces", o->input, "traces.csv from `shoal run`")->required();
                       sub.add_option("-o,--output", o->output, "output PNG")->required();
                       sub.add_option("--quantity", o->quantity,
                                      "column to plot: x, emitted, received, impedance")
                           ->capture_default_str();
                       sub.add_option("--title", o->title, "plot title");
                       sub.add_option("--event", o->events, "event marker TIME:LABEL (repeatable)");
                       sub.add_option("--width", o->width, "picture width [px]")->capture_default_str();
                       sub.add_option("--height", o->height, "picture height [px]")->capture_default_str();
                       return [o]() { return RunPlot(*o); };
                     });

}  // namespace
}  // namespace shoal::tools
