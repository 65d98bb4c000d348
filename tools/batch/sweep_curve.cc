#include "tools/batch/sweep_curve.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>

#include "tools/batch/sweep_value.h"
#include "tools/batch/toml_path.h"

namespace shoal::batch {
namespace {

bool ParseFinite(const std::string& text, double& value) {
  if (text.empty()) return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() && std::isfinite(value);
}

int RequireColumn(const ResultsTable& table,
                  const std::string& name,
                  const char* axis,
                  const SourceLocation& where) {
  const int c = table.Column(name);
  if (c >= 0) return c;
  const std::string nearest = NearestName(name, table.columns);
  throw InputError(
      where, fmt::format("sweep.plot.{} = '{}' is not a column of results.csv{}", axis, name,
                         nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest)));
}

}  // namespace

std::vector<LabelledCurve> SweepCurves(const ResultsTable& table,
                                       const std::string& x,
                                       const std::string& y,
                                       const std::vector<std::string>& group_by,
                                       const SourceLocation& where) {
  const int cx = RequireColumn(table, x, "x", where);
  const int cy = RequireColumn(table, y, "y", where);
  const int cs = RequireColumn(table, "status", "status", where);
  std::vector<int> cg;
  for (const std::string& g : group_by) cg.push_back(RequireColumn(table, g, "group", where));
  std::vector<std::string> labels;
  std::map<std::string, std::map<double, std::vector<double>>> groups;
  for (const auto& row : table.rows) {
    double xv = 0.0, yv = 0.0;
    if (row[cs] != "complete" || !ParseFinite(row[cx], xv) || !ParseFinite(row[cy], yv)) continue;
    std::string label;
    for (size_t g = 0; g < cg.size(); ++g) {
      label += fmt::format("{}{} = {}", g ? ", " : "", group_by[g], row[cg[g]]);
    }
    if (cg.empty()) label = y;
    if (!groups.count(label)) labels.push_back(label);
    groups[label][xv].push_back(yv);
  }
  if (groups.empty()) {
    throw InputError(where, fmt::format("no complete run has a number in column '{}' to plot", y));
  }
  std::vector<LabelledCurve> curves;
  for (const std::string& label : labels) {
    LabelledCurve curve{label, {}};
    for (const auto& [xv, ys] : groups[label]) {
      CurvePoint p;
      p.x = xv;
      p.count = ys.size();
      for (double v : ys) p.mean += v;
      p.mean /= static_cast<double>(ys.size());
      if (ys.size() > 1) {
        double sum = 0.0;
        for (double v : ys) sum += (v - p.mean) * (v - p.mean);
        p.stddev = std::sqrt(sum / static_cast<double>(ys.size() - 1));
      }
      curve.points.push_back(p);
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

std::string CurveCsv(const std::vector<LabelledCurve>& curves,
                     const std::string& x,
                     const std::string& y) {
  std::string out = fmt::format("curve,{},{}.mean,{}.std,count\n", x, y, y);
  for (const LabelledCurve& c : curves) {
    const std::string label =
        c.label.find(',') == std::string::npos ? c.label : "\"" + c.label + "\"";
    for (const CurvePoint& p : c.points) {
      out += fmt::format("{},{},{},{},{}\n", label, FormatReal(p.x), FormatReal(p.mean),
                         FormatReal(p.stddev), p.count);
    }
  }
  return out;
}

}  // namespace shoal::batch
