#include "swicp/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace swicp::sim {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;

int azimuthBin(float az, int bins) {
  int b = static_cast<int>(std::floor((az + std::numbers::pi_v<float>) / kTwoPi * static_cast<float>(bins)));
  b %= bins;
  return b < 0 ? b + bins : b;
}

Eigen::Vector3f swayedCenter(const Primitive& p, double time) {
  if (p.sway <= 0.0F) return p.center;
  const double w = 2.0 * std::numbers::pi * 0.45;  // gusts of roughly half a hertz
  return p.center + Eigen::Vector3f(p.sway * static_cast<float>(std::sin(w * time + p.phase)),
                                    p.sway * static_cast<float>(std::cos(0.77 * w * time + 1.3 * p.phase)), 0.0F);
}
}  // namespace

bool resolveHit(const Primitive& p, const Interval& in, const Eigen::Vector3f& o, const Eigen::Vector3f& d, Rng& rng,
                SurfaceHit& best) {
  float t = 0.0F;
  bool soft = false;
  Eigen::Vector3f normal = in.normal;
  switch (p.material) {
    case Material::solid:
      if (in.t_in <= 0.0F) return false;  // origin inside a solid: ignore (never happens for a sane scene)
      t = in.t_in;
      break;
    case Material::foliage: {
      if (std::max(in.t_in, 0.0F) >= best.t) return false;
      t = std::max(in.t_in, 0.0F) + static_cast<float>(rng.exponential(p.density));
      if (t >= in.t_out) return false;
      // Leaves face every way: perturb the normal so intensities scatter.
      normal = (in.normal + Eigen::Vector3f(static_cast<float>(rng.normal(0.0, 0.8)),
                                            static_cast<float>(rng.normal(0.0, 0.8)),
                                            static_cast<float>(rng.normal(0.0, 0.8))))
                   .normalized();
      soft = true;
      break;
    }
    case Material::porous: {
      if (in.t_in <= 0.0F || in.t_in >= best.t) return false;
      const Eigen::Vector3f q = o + in.t_in * d;
      // Holes are fixed in the world (5 cm mesh), so every scan sees the same fence.
      const auto h = hashCombine(static_cast<std::uint64_t>(std::llround(q.x() * 20.0F)),
                                 static_cast<std::uint64_t>(std::llround(q.y() * 20.0F)),
                                 static_cast<std::uint64_t>(std::llround(q.z() * 20.0F)));
      if (unitFromHash(h) < p.density) return false;
      t = in.t_in;
      break;
    }
  }
  if (t >= best.t || !std::isfinite(normal.x())) return false;
  best.t = t;
  best.normal = normal;
  best.label = p.label;
  best.instance = p.instance;
  best.reflectivity = p.reflectivity;
  best.soft = soft;
  return true;
}

void DynamicScene::build(std::vector<Primitive> primitives, const Eigen::Vector3f& sensor) {
  primitives_ = std::move(primitives);
  std::vector<std::vector<std::uint32_t>> bins(kBins);
  for (std::uint32_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    const float dx = p.center.x() - sensor.x();
    const float dy = p.center.y() - sensor.y();
    const float r = std::hypot(dx, dy);
    const float radius = p.boundingRadius() + 0.05F;
    if (r <= radius * 1.01F) {
      for (auto& b : bins) b.push_back(i);
      continue;
    }
    const float half = std::asin(std::min(1.0F, radius / r));
    const float az = std::atan2(dy, dx);
    const int b0 = azimuthBin(az - half, kBins);
    const int count = static_cast<int>(std::ceil(2.0F * half / kTwoPi * kBins)) + 1;
    for (int k = 0; k <= count; ++k) bins[static_cast<std::size_t>((b0 + k) % kBins)].push_back(i);
  }
  offsets_.assign(kBins + 1, 0);
  items_.clear();
  for (int b = 0; b < kBins; ++b) {
    items_.insert(items_.end(), bins[static_cast<std::size_t>(b)].begin(), bins[static_cast<std::size_t>(b)].end());
    offsets_[static_cast<std::size_t>(b) + 1] = static_cast<std::uint32_t>(items_.size());
  }
}

void DynamicScene::candidates(const Eigen::Vector3f& dir, const std::uint32_t*& begin,
                              const std::uint32_t*& end) const {
  if (items_.empty()) {
    begin = end = nullptr;
    return;
  }
  const auto b = static_cast<std::size_t>(azimuthBin(std::atan2(dir.y(), dir.x()), kBins));
  begin = items_.data() + offsets_[b];
  end = items_.data() + offsets_[b + 1];
}

World::World(Terrain terrain, std::vector<Primitive> statics, float grass_mfp)
    : terrain_(std::move(terrain)), statics_(std::move(statics)), grass_mfp_(grass_mfp) {
  buildGrid();
}

void World::buildGrid() {
  if (statics_.empty()) return;
  float xmin = kInf, ymin = kInf, xmax = -kInf, ymax = -kInf;
  for (const auto& p : statics_) {
    const float r = p.boundingRadius() + p.sway;
    xmin = std::min(xmin, p.center.x() - r);
    ymin = std::min(ymin, p.center.y() - r);
    xmax = std::max(xmax, p.center.x() + r);
    ymax = std::max(ymax, p.center.y() + r);
  }
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>((xmax - xmin) / cell_) + 1;
  ny_ = static_cast<int>((ymax - ymin) / cell_) + 1;
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  auto for_cells = [&](const Primitive& p, auto&& fn) {
    const float r = p.boundingRadius() + p.sway;
    const int i0 = std::max(0, static_cast<int>((p.center.x() - r - x0_) / cell_));
    const int i1 = std::min(nx_ - 1, static_cast<int>((p.center.x() + r - x0_) / cell_));
    const int j0 = std::max(0, static_cast<int>((p.center.y() - r - y0_) / cell_));
    const int j1 = std::min(ny_ - 1, static_cast<int>((p.center.y() + r - y0_) / cell_));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) fn(static_cast<std::size_t>(j) * nx_ + i);
  };
  for (const auto& p : statics_) for_cells(p, [&](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  offsets_ = counts;
  items_.assign(offsets_.back(), 0);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t i = 0; i < statics_.size(); ++i)
    for_cells(statics_[i], [&](std::size_t c) { items_[fill[c]++] = i; });
}

void World::testStatic(std::uint32_t index, const Eigen::Vector3f& o, const Eigen::Vector3f& d, double time, Rng& rng,
                       SurfaceHit& best) const {
  const Primitive& p = statics_[index];
  Interval in;
  if (!intersect(p, swayedCenter(p, time), o, d, in)) return;
  if (in.t_in >= best.t) return;
  resolveHit(p, in, o, d, rng, best);
}

bool World::trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tmax, double time,
                  const DynamicScene& dynamic, Rng& rng, TraceScratch& scratch, SurfaceHit& hit) const {
  SurfaceHit best;
  best.t = tmax;
  GroundHit g;
  if (terrain_.trace(origin, dir, tmax, grass_mfp_, rng, g)) {
    best.t = g.t;
    best.normal = g.normal;
    best.label = g.label;
    best.instance = 0;
    best.reflectivity = g.reflectivity;
    best.soft = g.in_grass;
  }
  const float t_ground = best.t;
  if (nx_ > 0) {
    if (scratch.stamp.size() != statics_.size()) scratch.stamp.assign(statics_.size(), 0);
    if (++scratch.ray == 0) {
      std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
      scratch.ray = 1;
    }
    // 2D DDA from the origin to the current best distance.
    float gx = (origin.x() - x0_) / cell_;
    float gy = (origin.y() - y0_) / cell_;
    int i = static_cast<int>(std::floor(gx));
    int j = static_cast<int>(std::floor(gy));
    const int si = dir.x() >= 0.0F ? 1 : -1;
    const int sj = dir.y() >= 0.0F ? 1 : -1;
    const float ix = std::fabs(dir.x()) > 1e-9F ? 1.0F / dir.x() : kInf;
    const float iy = std::fabs(dir.y()) > 1e-9F ? 1.0F / dir.y() : kInf;
    float tx = std::isinf(ix) ? kInf : ((static_cast<float>(i + (si > 0)) * cell_ + x0_) - origin.x()) * ix;
    float ty = std::isinf(iy) ? kInf : ((static_cast<float>(j + (sj > 0)) * cell_ + y0_) - origin.y()) * iy;
    const float dtx = std::isinf(ix) ? kInf : cell_ * std::fabs(ix);
    const float dty = std::isinf(iy) ? kInf : cell_ * std::fabs(iy);
    float t_cell = 0.0F;
    while (t_cell < best.t) {
      const bool inside = i >= 0 && j >= 0 && i < nx_ && j < ny_;
      if (inside) {
        const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
        for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k) {
          const std::uint32_t idx = items_[k];
          if (scratch.stamp[idx] == scratch.ray) continue;
          scratch.stamp[idx] = scratch.ray;
          testStatic(idx, origin, dir, time, rng, best);
        }
      } else if ((i < 0 && si < 0) || (j < 0 && sj < 0) || (i >= nx_ && si > 0) || (j >= ny_ && sj > 0)) {
        break;  // leaving the grid for good
      }
      if (tx < ty) {
        t_cell = tx;
        tx += dtx;
        i += si;
      } else {
        t_cell = ty;
        ty += dty;
        j += sj;
      }
    }
  }
  const std::uint32_t* b = nullptr;
  const std::uint32_t* e = nullptr;
  dynamic.candidates(dir, b, e);
  for (; b != e; ++b) {
    const Primitive& p = dynamic.primitives()[*b];
    Interval in;
    if (intersect(p, p.center, origin, dir, in) && in.t_in < best.t) resolveHit(p, in, origin, dir, rng, best);
  }
  if (best.t >= tmax) return false;
  (void)t_ground;
  hit = best;
  return true;
}

}  // namespace swicp::sim
