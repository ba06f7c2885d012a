#include "swicp/eval/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "swicp/core/error.hpp"

namespace swicp::eval {
namespace {

struct View {
  int axis_h = 0;                         // coordinate plotted to the right
  int axis_v = 2;                         // coordinate plotted upwards
  double min_h = 0, min_v = 0, span = 1;  // square data window (equal aspect)
  double origin_px = 70, plot_px = 660;
};

std::string num(double v) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.2f", v);
  return buffer.data();
}

/// A grid label with just the decimals the step needs, and never "-0".
std::string tickLabel(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  if (std::abs(value) < 0.5 * step) value = 0.0;
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*f", decimals, value);
  return buffer.data();
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Drops the axis along which the ground truth varies least (vertical for a driving car).
std::array<int, 2> plottedAxes(const Trajectory& gt) {
  std::array<double, 3> range{};
  for (int a = 0; a < 3; ++a) {
    double lo = std::numeric_limits<double>::max();
    double hi = std::numeric_limits<double>::lowest();
    for (const auto& p : gt) {
      lo = std::min(lo, p.translation()[a]);
      hi = std::max(hi, p.translation()[a]);
    }
    range[static_cast<std::size_t>(a)] = gt.empty() ? 0.0 : hi - lo;
  }
  const int dropped = static_cast<int>(std::min_element(range.begin(), range.end()) - range.begin());
  if (dropped == 0) return {1, 2};
  if (dropped == 1) return {0, 2};
  return {0, 1};
}

View makeView(const Trajectory& gt, const Trajectory& est, int size_px) {
  View view;
  const auto axes = plottedAxes(gt);
  view.axis_h = axes[0];
  view.axis_v = axes[1];
  double lo_h = std::numeric_limits<double>::max(), hi_h = std::numeric_limits<double>::lowest();
  double lo_v = lo_h, hi_v = hi_h;
  for (const Trajectory* t : {&gt, &est}) {
    for (const auto& p : *t) {
      lo_h = std::min(lo_h, p.translation()[view.axis_h]);
      hi_h = std::max(hi_h, p.translation()[view.axis_h]);
      lo_v = std::min(lo_v, p.translation()[view.axis_v]);
      hi_v = std::max(hi_v, p.translation()[view.axis_v]);
    }
  }
  view.span = std::max({hi_h - lo_h, hi_v - lo_v, 1.0}) * 1.05;
  view.min_h = 0.5 * (lo_h + hi_h) - 0.5 * view.span;
  view.min_v = 0.5 * (lo_v + hi_v) - 0.5 * view.span;
  view.plot_px = size_px - 2 * view.origin_px;
  return view;
}

double toX(const View& v, double h) { return v.origin_px + (h - v.min_h) / v.span * v.plot_px; }
double toY(const View& v, double vert) { return v.origin_px + v.plot_px - (vert - v.min_v) / v.span * v.plot_px; }

/// 1, 2 or 5 times a power of ten, giving 4-10 grid lines over the window.
double niceStep(double span) {
  const double raw = span / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

void writeGrid(std::ofstream& out, const View& v) {
  const char* names = "xyz";
  const double step = niceStep(v.span);
  const double right = v.origin_px + v.plot_px;
  const double bottom = v.origin_px + v.plot_px;
  out << "<g stroke=\"#dddddd\" stroke-width=\"1\" font-size=\"12\" fill=\"#444444\">\n";
  for (double h = std::ceil(v.min_h / step) * step; h <= v.min_h + v.span; h += step) {
    const double x = toX(v, h);
    out << "<line x1=\"" << num(x) << "\" y1=\"" << v.origin_px << "\" x2=\"" << num(x) << "\" y2=\"" << bottom
        << "\"/><text stroke=\"none\" x=\"" << num(x) << "\" y=\"" << bottom + 18 << "\" text-anchor=\"middle\">"
        << tickLabel(h, step) << "</text>\n";
  }
  for (double u = std::ceil(v.min_v / step) * step; u <= v.min_v + v.span; u += step) {
    const double y = toY(v, u);
    out << "<line x1=\"" << v.origin_px << "\" y1=\"" << num(y) << "\" x2=\"" << right << "\" y2=\"" << num(y)
        << "\"/><text stroke=\"none\" x=\"" << v.origin_px - 6 << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">"
        << tickLabel(u, step) << "</text>\n";
  }
  out << "</g>\n<rect x=\"" << v.origin_px << "\" y=\"" << v.origin_px << "\" width=\"" << v.plot_px << "\" height=\""
      << v.plot_px << "\" fill=\"none\" stroke=\"#333333\"/>\n";
  out << "<text x=\"" << v.origin_px + v.plot_px / 2 << "\" y=\"" << bottom + 40
      << "\" text-anchor=\"middle\" font-size=\"14\">" << names[v.axis_h] << " [m] (grid " << tickLabel(step, step)
      << " m)</text>\n";
  out << "<text x=\"18\" y=\"" << v.origin_px + v.plot_px / 2 << "\" text-anchor=\"middle\" font-size=\"14\" "
      << "transform=\"rotate(-90 18 " << v.origin_px + v.plot_px / 2 << ")\">" << names[v.axis_v] << " [m]</text>\n";
}

void writePath(std::ofstream& out, const View& v, const Trajectory& t, const char* colour, const char* dash) {
  if (t.empty()) return;
  out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" " << dash << "points=\"";
  for (const auto& p : t)
    out << num(toX(v, p.translation()[v.axis_h])) << ',' << num(toY(v, p.translation()[v.axis_v])) << ' ';
  out << "\"/>\n";
}

void writeLegend(std::ofstream& out, const View& v, const std::string& title, const Trajectory& gt) {
  const double x = v.origin_px + 10;
  const double y = v.origin_px + 20;
  out << "<text x=\"" << v.origin_px << "\" y=\"" << v.origin_px - 20 << "\" font-size=\"16\">" << xmlEscape(title)
      << "</text>\n";
  out << "<rect x=\"" << x - 5 << "\" y=\"" << y - 14 << "\" width=\"170\" height=\"64\" fill=\"white\" "
      << "fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
  out << "<line x1=\"" << x << "\" y1=\"" << y - 4 << "\" x2=\"" << x + 30 << "\" y2=\"" << y - 4
      << "\" stroke=\"black\" stroke-width=\"2\"/><text x=\"" << x + 38 << "\" y=\"" << y << "\" font-size=\"13\">"
      << "ground truth</text>\n";
  out << "<line x1=\"" << x << "\" y1=\"" << y + 16 << "\" x2=\"" << x + 30 << "\" y2=\"" << y + 16
      << "\" stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"6,3\"/><text x=\"" << x + 38 << "\" y=\""
      << y + 20 << "\" font-size=\"13\">estimate</text>\n";
  out << "<circle cx=\"" << x + 15 << "\" cy=\"" << y + 36 << "\" r=\"5\" fill=\"#2ca02c\"/><text x=\"" << x + 38
      << "\" y=\"" << y + 40 << "\" font-size=\"13\">start</text>\n";
  if (!gt.empty()) {
    const auto& p = gt.front().translation();
    out << "<circle cx=\"" << num(toX(v, p[v.axis_h])) << "\" cy=\"" << num(toY(v, p[v.axis_v]))
        << "\" r=\"5\" fill=\"#2ca02c\"/>\n";
  }
}

}  // namespace

void writeTrajectorySvg(const std::filesystem::path& path, const Trajectory& gt, const Trajectory& est,
                        const SvgOptions& options) {
  if (gt.empty()) fail(path, "cannot plot an empty ground-truth trajectory");
  const int size = std::max(options.size_px, 300);
  const View view = makeView(gt, est, size);
  std::ofstream out(path, std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size
      << "\" height=\"" << size << "\" viewBox=\"0 0 " << size << ' ' << size
      << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  writeGrid(out, view);
  writePath(out, view, gt, "black", "");
  writePath(out, view, est, "#d62728", "stroke-dasharray=\"6,3\" ");
  writeLegend(out, view, options.title, gt);
  out << "</svg>\n";
  out.close();
  if (!out) fail(path, "write failed");
}

}  // namespace swicp::eval
