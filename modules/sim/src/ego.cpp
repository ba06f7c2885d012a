#include "swicp/sim/ego.hpp"

#include <algorithm>
#include <cmath>

namespace swicp::sim {

std::vector<double> planArcLength(const Path2D& path, const SpeedPlan& plan, double s_start, double dt,
                                  std::size_t count, Rng& rng) {
  std::vector<double> out;
  out.reserve(count);
  double s = s_start;
  double v = 0.5 * (plan.v_min + plan.v_max);
  double cruise = rng.uniform(plan.v_min, plan.v_max);
  double next_change = s + rng.uniform(plan.change_min, plan.change_max);
  std::vector<double> stops = plan.stops;
  std::sort(stops.begin(), stops.end());
  std::size_t next_stop = 0;
  while (next_stop < stops.size() && stops[next_stop] < s + 5.0) ++next_stop;
  double waiting = 0.0;
  const double end = path.length() - 5.0;
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(s);
    if (s > next_change) {
      cruise = rng.uniform(plan.v_min, plan.v_max);
      next_change = s + rng.uniform(plan.change_min, plan.change_max);
    }
    if (waiting > 0.0) {
      waiting -= dt;
      continue;
    }
    // Target: cruise, limited by the sharpest curve within the next 3 s and by braking distance to a stop.
    double target = cruise;
    const double kappa = path.maxCurvature(s, s + std::max(10.0, 3.0 * v));
    if (kappa > 1e-6) target = std::min(target, std::sqrt(plan.lateral_accel / kappa));
    double gap = end - s;
    if (next_stop < stops.size()) gap = std::min(gap, stops[next_stop] - s);
    target = std::min(target, std::sqrt(2.0 * 0.8 * plan.decel * std::max(0.0, gap - 1.0)));
    const double a = std::clamp((target - v) / 1.0, -plan.decel, plan.accel);
    v = std::max(0.0, v + a * dt);
    s += v * dt;
    if (next_stop < stops.size() && stops[next_stop] - s < 1.5 && v < 0.4) {
      v = 0.0;
      waiting = rng.uniform(plan.stop_min, plan.stop_max);
      ++next_stop;
    }
    s = std::min(s, end);
  }
  return out;
}

EgoMotion EgoMotion::driven(const Path2D& road, double lateral, const std::vector<double>& arc_length,
                            const std::function<double(double, double)>& height, double mount_height) {
  EgoMotion ego;
  const double half_base = 1.35;
  const double half_track = 0.8;
  for (std::size_t k = 0; k < arc_length.size(); ++k) {
    const double s = arc_length[k];
    const PathSample ps = road.at(s);
    const Eigen::Vector2d c = road.offsetPoint(s, lateral);
    const Eigen::Vector2d f(std::cos(ps.heading), std::sin(ps.heading));
    const Eigen::Vector2d l(-f.y(), f.x());
    auto h = [&](const Eigen::Vector2d& p) { return height(p.x(), p.y()); };
    const double front = 0.5 * (h(c + half_base * f + half_track * l) + h(c + half_base * f - half_track * l));
    const double rear = 0.5 * (h(c - half_base * f + half_track * l) + h(c - half_base * f - half_track * l));
    const double left = 0.5 * (h(c + half_base * f + half_track * l) + h(c - half_base * f + half_track * l));
    const double right = 0.5 * (h(c + half_base * f - half_track * l) + h(c - half_base * f - half_track * l));
    // Body dives under braking and squats under acceleration (about 0.3 degrees per m/s^2).
    double accel = 0.0;
    if (k >= 1 && k + 1 < arc_length.size())
      accel = (arc_length[k + 1] - 2.0 * s + arc_length[k - 1]) / (kTableDt * kTableDt);
    const double pitch = -std::atan2(front - rear, 2.0 * half_base) - 0.005 * std::clamp(accel, -4.0, 4.0);
    const double roll = std::atan2(left - right, 2.0 * half_track);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(ps.heading, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    const double ground = 0.25 * (front + rear + left + right);
    // The sensor sits mount_height above the ground along the body's up axis.
    const Eigen::Vector3d pos = Eigen::Vector3d(c.x(), c.y(), ground) + q * Eigen::Vector3d(0, 0, mount_height);
    ego.positions_.push_back(pos);
    ego.rotations_.push_back(q);
    ego.arc_.push_back(s);
  }
  // Smooth the per-step accelerations' pitch jitter out of the table (3-tap average of quaternions is
  // not needed: the arc-length plan is already C1).
  return ego;
}

EgoMotion EgoMotion::recorded(const PoseList& poses, double period) {
  EgoMotion ego;
  ego.dt_ = period;
  double arc = 0.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (k > 0) arc += (poses[k].translation() - poses[k - 1].translation()).head<2>().norm();
    ego.positions_.push_back(poses[k].translation());
    ego.rotations_.emplace_back(poses[k].rotation());
    ego.arc_.push_back(arc);
  }
  return ego;
}

EgoMotion EgoMotion::tabulated(const PoseList& poses, const std::vector<double>& road_arc, double dt) {
  EgoMotion ego;
  ego.dt_ = dt;
  for (const auto& p : poses) {
    ego.positions_.push_back(p.translation());
    ego.rotations_.emplace_back(p.rotation());
  }
  ego.arc_ = road_arc;
  return ego;
}

Eigen::Isometry3d EgoMotion::pose(double t) const {
  const double u = std::clamp(t / dt_, 0.0, static_cast<double>(positions_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), positions_.size() - 1);
  const std::size_t j = std::min(i + 1, positions_.size() - 1);
  const double f = u - static_cast<double>(i);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotations_[i].slerp(f, rotations_[j]).toRotationMatrix();
  out.translation() = positions_[i] + f * (positions_[j] - positions_[i]);
  return out;
}

double EgoMotion::arcLength(double t) const {
  const double u = std::clamp(t / dt_, 0.0, static_cast<double>(arc_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), arc_.size() - 1);
  const std::size_t j = std::min(i + 1, arc_.size() - 1);
  return arc_[i] + (u - static_cast<double>(i)) * (arc_[j] - arc_[i]);
}

}  // namespace swicp::sim
