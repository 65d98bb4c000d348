// `shoal plot traces.csv -o plot.png`: time-series lanes (one per device) of one column of a
// traces.csv written by `shoal run` (time, device, x, emitted, received[, impedance]); with
// --quantity impedance an overlaid impedance-against-time plot (current mode). Every column is
// labelled with its own unit, read from the header name and the row's mode (see ColumnUnit).
// Dense signals are drawn as their min/max envelope per pixel column (automatic when a device
// has more samples than the plot has pixel columns; --envelope / --no-envelope force it).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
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
  bool envelope = false;
  bool no_envelope = false;
};

// One CSV cell: its text and its 1-based column in the line (for error locations).
struct Cell {
  std::string text;
  int column = 1;
};

std::vector<Cell> SplitCsv(const std::string& line) {
  std::vector<Cell> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int col = static_cast<int>(start) + 1;
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') {
      cell.erase(cell.begin());
      ++col;
    }
    out.push_back({cell, col});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// A finite number, or NaN for an empty cell when `allow_empty` (a value the row does not have,
// e.g. x of a current-mode device). Anything else is an InputError at the cell's place.
double ParseNumber(const Cell& cell, const SourceLocation& line, const std::string& column,
                   bool allow_empty) {
  const SourceLocation where{line.file, line.line, cell.column};
  const std::string& text = cell.text;
  if (text.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
    throw InputError(where, "column '" + column + "': empty; a number is required here");
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    throw InputError(where, "column '" + column + "': '" + text + "' is not a number");
  }
  if (errno == ERANGE && std::fabs(v) > 1.0) {
    throw InputError(where, "column '" + column + "': '" + text +
                                "' is beyond the largest double (|v| <= 1.8e308)");
  }
  if (!std::isfinite(v)) {
    throw InputError(where, "column '" + column + "': '" + text +
                                "' is not a finite number (inf and nan are not plotted)");
  }
  return v;  // values below the smallest double round to it or to 0
}

// The unit of column `name` in a row of a potential-mode (false) or current-mode (true)
// device, as engine/run_result.h defines traces.csv: x, emitted and received are map units in
// potential mode; in current mode emitted is the RMS drive voltage [V], received the RMS
// current [A] and impedance their ratio [Ω]. Other columns: by a unit suffix of the name
// (_ohm, _v, _a, _s, _m, _hz, _w), else none.
std::string ColumnUnit(const std::string& name, bool current_mode) {
  if (name == "x") return "map units";
  if (name == "emitted") return current_mode ? "V" : "map units";
  if (name == "received") return current_mode ? "A" : "map units";
  if (name == "impedance") return "Ω";
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_ohm", "Ω"}, {"_v", "V"}, {"_a", "A"}, {"_s", "s"}, {"_m", "m"}, {"_hz", "Hz"}, {"_w", "W"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

struct DeviceTrace {
  render::TimeSeries series;
  bool current_mode = false;  // a row with an impedance value
  size_t values = 0;          // non-empty cells of the plotted column
};

// Series per device (in order of first appearance) of column `quantity` against time.
std::vector<DeviceTrace> ReadTraces(const std::string& path, const std::string& quantity) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot open traces file");
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line)) throw InputError(SourceLocation{path, 1, 0}, "empty file; expected a header");
  const std::vector<Cell> header = SplitCsv(line);
  auto find = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i].text == name) return static_cast<int>(i);
    }
    return -1;
  };
  auto column = [&](const std::string& name, const std::string& why) {
    const int c = find(name);
    if (c >= 0) return c;
    std::string have;
    for (const auto& h : header) {
      if (h.text != "time" && h.text != "device") have += (have.empty() ? "" : ", ") + h.text;
    }
    throw InputError(SourceLocation{path, 1, 1},
                     "no column '" + name + "'" + why + " (plottable columns: " + have + ")");
  };
  const int c_time = column("time", ""), c_device = column("device", "");
  if (quantity == "time" || quantity == "device") {
    throw InputError(SourceLocation{"--quantity", 0, 0},
                     "'" + quantity + "' is not a data column; name one of the header's others");
  }
  const int c_value = column(quantity, " for --quantity");
  const int c_impedance = find("impedance");
  std::vector<DeviceTrace> traces;
  std::map<std::string, size_t> index;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<Cell> cells = SplitCsv(line);
    const SourceLocation where{path, line_no, 0};
    if (cells.size() != header.size()) {
      throw InputError(SourceLocation{path, line_no, 1},
                       std::to_string(cells.size()) + " columns; the header has " +
                           std::to_string(header.size()));
    }
    const Cell& device_cell = cells[static_cast<size_t>(c_device)];
    if (device_cell.text.empty()) {
      throw InputError(SourceLocation{path, line_no, device_cell.column}, "column 'device': empty");
    }
    auto it = index.find(device_cell.text);
    if (it == index.end()) {
      it = index.emplace(device_cell.text, traces.size()).first;
      traces.push_back({{device_cell.text, {}, {}}, false, 0});
    }
    DeviceTrace& d = traces[it->second];
    const Cell& time_cell = cells[static_cast<size_t>(c_time)];
    const double t = ParseNumber(time_cell, where, "time", false);
    if (!d.series.t.empty() && t < d.series.t.back()) {
      throw InputError(SourceLocation{path, line_no, time_cell.column},
                       "device '" + device_cell.text + "': time " + time_cell.text + " goes backwards");
    }
    const double v = ParseNumber(cells[static_cast<size_t>(c_value)], where, quantity, true);
    if (c_impedance >= 0 && !cells[static_cast<size_t>(c_impedance)].text.empty()) d.current_mode = true;
    d.values += std::isfinite(v);
    d.series.t.push_back(t);
    d.series.y.push_back(v);
  }
  if (traces.empty()) throw InputError(SourceLocation{path, line_no, 0}, "no data rows");
  return traces;
}

std::vector<render::PlotEvent> ParseEvents(const std::vector<std::string>& specs) {
  std::vector<render::PlotEvent> events;
  for (const std::string& e : specs) {
    const size_t colon = e.find(':');
    const SourceLocation where{"--event", 0, 0};
    if (colon == std::string::npos) throw InputError(where, "'" + e + "': expected TIME:LABEL, e.g. 2.0:D2 on");
    events.push_back({ParseNumber({e.substr(0, colon), 1}, where, "time", false), e.substr(colon + 1)});
  }
  return events;
}

int RunPlot(const PlotOptions& o) {
  if (o.envelope && o.no_envelope) {
    throw InputError(SourceLocation{"--envelope", 0, 0}, "and --no-envelope exclude each other");
  }
  const render::EnvelopeMode envelope = o.envelope      ? render::EnvelopeMode::kOn
                                        : o.no_envelope ? render::EnvelopeMode::kOff
                                                        : render::EnvelopeMode::kAuto;
  std::vector<DeviceTrace> traces = ReadTraces(o.input, o.quantity);
  const std::vector<render::PlotEvent> events = ParseEvents(o.events);
  // Devices without any value in the column (e.g. x of a current-mode device) are left out.
  std::vector<DeviceTrace> shown;
  std::string skipped;
  for (DeviceTrace& d : traces) {
    if (d.values > 0) {
      shown.push_back(std::move(d));
    } else {
      skipped += (skipped.empty() ? "" : ", ") + d.series.label;
    }
  }
  if (shown.empty()) {
    throw InputError(SourceLocation{o.input, 0, 0},
                     "column '" + o.quantity + "' has no values for any device");
  }
  if (!skipped.empty()) {
    std::fprintf(stderr, "shoal plot: no '%s' values for %s: left out\n", o.quantity.c_str(),
                 skipped.c_str());
  }
  // One unit for all lanes, or each lane its unit and scale when the modes give different ones.
  const std::string unit = ColumnUnit(o.quantity, shown.front().current_mode);
  bool same_unit = true;
  for (const DeviceTrace& d : shown) same_unit = same_unit && ColumnUnit(o.quantity, d.current_mode) == unit;
  std::vector<render::TimeSeries> series;
  for (DeviceTrace& d : shown) {
    render::TimeSeries s = std::move(d.series);
    if (!same_unit) s.label += " [" + ColumnUnit(o.quantity, d.current_mode) + "]";
    series.push_back(std::move(s));
  }

  render::Renderer renderer;
  render::Image image;
  const std::string title =
      o.title.empty() ? o.quantity + " of " + std::to_string(series.size()) +
                            (series.size() == 1 ? " device (" : " devices (") + o.input + ")"
                      : o.title;
  if (o.quantity == "impedance") {
    std::vector<render::LineSeries> lines;
    for (const auto& s : series) lines.push_back({s.label, s.t, s.y});
    render::LinePlotOptions lo = render::ImpedancePlotOptions();
    lo.frame = {o.width, o.height, title, ""};
    lo.envelope = envelope;
    image = render::RenderLinePlot(renderer, lines, events, lo);
  } else {
    render::TimeSeriesPlotOptions to;
    to.frame = {o.width, o.height, title, ""};
    to.quantity = o.quantity;
    to.unit = same_unit ? unit : "";
    to.shared_scale = same_unit;
    to.envelope = envelope;
    image = render::RenderTimeSeriesPlot(renderer, series, events, to);
  }
  // The unit also goes into the PNG (tEXt is Latin-1: "Ohm" for Ω).
  render::PngMetadata meta = render::MakePngMetadata(o.input, series.front().t.back(), o.quantity);
  std::string unit_text;
  for (const DeviceTrace& d : shown) {
    std::string u = ColumnUnit(o.quantity, d.current_mode);
    if (u == "Ω") u = "Ohm";
    if (u.empty()) u = "none";
    if (unit_text.find(u) == std::string::npos) unit_text += (unit_text.empty() ? "" : ", ") + u;
  }
  meta["unit"] = unit_text;
  render::WritePng(o.output, image, meta);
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
                                      "column to plot: x, emitted, received, impedance or any "
                                      "other data column of the header")
                           ->capture_default_str();
                       sub.add_option("--title", o->title, "plot title");
                       sub.add_option("--event", o->events, "event marker TIME:LABEL (repeatable)");
                       sub.add_option("--width", o->width, "picture width [px]")->capture_default_str();
                       sub.add_option("--height", o->height, "picture height [px]")->capture_default_str();
                       sub.add_flag("--envelope", o->envelope,
                                    "draw every device as its min/max envelope per pixel column "
                                    "(default: only when it has more samples than pixel columns)");
                       sub.add_flag("--no-envelope", o->no_envelope,
                                    "always draw lines through the samples");
                       return [o]() { return RunPlot(*o); };
                     });

}  // namespace
}  // namespace shoal::tools
