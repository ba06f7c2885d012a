#include "swicp/sim/path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swicp::sim {

namespace {
double wrapAngle(double a) {
  while (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}
}  // namespace

Path2D Path2D::fromPolyline(const Points2d& points, const std::vector<double>& z) {
  Path2D path;
  if (points.empty()) return path;
  const bool has_z = z.size() == points.size();
  path.points_.push_back(points.front());
  path.z_.push_back(has_z ? z.front() : 0.0);
  double carried = 0.0;  // distance walked since the last emitted sample
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d a = points[i - 1];
    const Eigen::Vector2d b = points[i];
    const double len = (b - a).norm();
    if (len < 1e-9) continue;
    double s = kSpacing - carried;
    while (s <= len) {
      const double f = s / len;
      path.points_.push_back(a + f * (b - a));
      path.z_.push_back(has_z ? z[i - 1] + f * (z[i] - z[i - 1]) : 0.0);
      s += kSpacing;
    }
    carried = len - (s - kSpacing);
  }
  path.computeDerived();
  return path;
}

Path2D Path2D::fromCurvature(const Eigen::Vector2d& start, double heading, const std::vector<double>& curvature) {
  Path2D path;
  Eigen::Vector2d p = start;
  double h = heading;
  path.points_.push_back(p);
  for (double k : curvature) {
    // Midpoint integration keeps long arcs from drifting off their radius.
    const double mid = h + 0.5 * k * kSpacing;
    p += kSpacing * Eigen::Vector2d(std::cos(mid), std::sin(mid));
    h += k * kSpacing;
    path.points_.push_back(p);
  }
  path.z_.assign(path.points_.size(), 0.0);
  path.computeDerived();
  return path;
}

void Path2D::computeDerived() {
  const std::size_t n = points_.size();
  heading_.assign(n, 0.0);
  curvature_.assign(n, 0.0);
  if (n < 2) return;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 < n ? i + 1 : n - 1;
    const Eigen::Vector2d d = points_[b] - points_[a];
    heading_[i] = std::atan2(d.y(), d.x());
  }
  for (std::size_t i = 1; i + 1 < n; ++i)
    curvature_[i] = wrapAngle(heading_[i + 1] - heading_[i - 1]) / (2.0 * kSpacing);
  curvature_[0] = curvature_[1 < n - 1 ? 1 : 0];
  curvature_[n - 1] = curvature_[n >= 2 ? n - 2 : 0];
}

PathSample Path2D::at(double s) const {
  PathSample out;
  if (points_.empty()) return out;
  const double u = std::clamp(s / kSpacing, 0.0, static_cast<double>(points_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), points_.size() - 1);
  const std::size_t j = std::min(i + 1, points_.size() - 1);
  const double f = u - static_cast<double>(i);
  out.position = points_[i] + f * (points_[j] - points_[i]);
  out.heading = heading_[i] + f * wrapAngle(heading_[j] - heading_[i]);
  out.curvature = curvature_[i] + f * (curvature_[j] - curvature_[i]);
  out.z = z_[i] + f * (z_[j] - z_[i]);
  return out;
}

Eigen::Vector2d Path2D::offsetPoint(double s, double lateral) const {
  const PathSample p = at(s);
  return p.position + lateral * Eigen::Vector2d(-std::sin(p.heading), std::cos(p.heading));
}

double Path2D::maxCurvature(double s0, double s1) const {
  if (points_.empty()) return 0.0;
  const auto last = static_cast<double>(points_.size() - 1);
  const auto i0 = static_cast<std::size_t>(std::clamp(s0 / kSpacing, 0.0, last));
  const auto i1 = static_cast<std::size_t>(std::clamp(s1 / kSpacing, 0.0, last));
  double m = 0.0;
  for (std::size_t i = i0; i <= i1; ++i) m = std::max(m, std::fabs(curvature_[i]));
  return m;
}

}  // namespace swicp::sim
