#include "swicp/sim/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swicp::sim {

namespace {
constexpr int kCorners = Terrain::kCells + 1;
constexpr int kBlocksPerChunk = Terrain::kCells / Terrain::kBlockCells;
constexpr float kBlockSize = Terrain::kBlockCells * Terrain::kCell;
constexpr float kInf = std::numeric_limits<float>::infinity();

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
}  // namespace

std::pair<int, int> Terrain::chunkOf(double x, double y) {
  return {static_cast<int>(std::floor(x / kChunkSize)), static_cast<int>(std::floor(y / kChunkSize))};
}

void Terrain::build(const GroundSource& source, std::vector<std::pair<int, int>> chunks) {
  std::sort(chunks.begin(), chunks.end());
  chunks.erase(std::unique(chunks.begin(), chunks.end()), chunks.end());
  chunks_.clear();
  index_.clear();
  if (chunks.empty()) return;
  int x_lo = chunks.front().first, x_hi = x_lo, y_lo = chunks.front().second, y_hi = y_lo;
  for (const auto& [cx, cy] : chunks) {
    x_lo = std::min(x_lo, cx);
    x_hi = std::max(x_hi, cx);
    y_lo = std::min(y_lo, cy);
    y_hi = std::max(y_hi, cy);
  }
  cx0_ = x_lo;
  cy0_ = y_lo;
  nx_ = x_hi - x_lo + 1;
  ny_ = y_hi - y_lo + 1;
  index_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
  for (const auto& [cx, cy] : chunks) {
    auto chunk = std::make_unique<Chunk>();
    chunk->height.resize(kCorners * kCorners);
    chunk->grass.resize(kCorners * kCorners);
    chunk->label.resize(kCells * kCells);
    chunk->reflectivity.resize(kCells * kCells);
    source.fillChunk(cx * kChunkSize, cy * kChunkSize, kCell, kCells, chunk->height.data(), chunk->grass.data(),
                     chunk->label.data(), chunk->reflectivity.data());
    chunk->block_top.assign(kBlocksPerChunk * kBlocksPerChunk, -kInf);
    for (int j = 0; j < kCorners; ++j) {
      for (int i = 0; i < kCorners; ++i) {
        const float top = chunk->height[j * kCorners + i] + chunk->grass[j * kCorners + i];
        // A corner on a block edge bounds both neighbouring blocks.
        for (int bj = std::max(0, (j - 1) / kBlockCells); bj <= std::min(kBlocksPerChunk - 1, j / kBlockCells); ++bj)
          for (int bi = std::max(0, (i - 1) / kBlockCells); bi <= std::min(kBlocksPerChunk - 1, i / kBlockCells); ++bi)
            chunk->block_top[bj * kBlocksPerChunk + bi] = std::max(chunk->block_top[bj * kBlocksPerChunk + bi], top);
      }
    }
    index_[static_cast<std::size_t>(cy - cy0_) * nx_ + (cx - cx0_)] = static_cast<int>(chunks_.size());
    chunks_.push_back(std::move(chunk));
  }
}

const Terrain::Chunk* Terrain::chunkAt(int cx, int cy) const {
  const int ix = cx - cx0_;
  const int iy = cy - cy0_;
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return nullptr;
  const int k = index_[static_cast<std::size_t>(iy) * nx_ + ix];
  return k < 0 ? nullptr : chunks_[static_cast<std::size_t>(k)].get();
}

bool Terrain::field(float x, float y, bool with_grass, float& value) const {
  const float gxf = x / kCell;
  const float gyf = y / kCell;
  const float fgx = std::floor(gxf);
  const float fgy = std::floor(gyf);
  const int gx = static_cast<int>(fgx);
  const int gy = static_cast<int>(fgy);
  const Chunk* c = chunkAt(floorDiv(gx, kCells), floorDiv(gy, kCells));
  if (c == nullptr) return false;
  const int i = gx - floorDiv(gx, kCells) * kCells;
  const int j = gy - floorDiv(gy, kCells) * kCells;
  const float fx = gxf - fgx;
  const float fy = gyf - fgy;
  const int k = j * kCorners + i;
  auto at = [&](int off) { return c->height[k + off] + (with_grass ? c->grass[k + off] : 0.0F); };
  const float a = at(0) + fx * (at(1) - at(0));
  const float b = at(kCorners) + fx * (at(kCorners + 1) - at(kCorners));
  value = a + fy * (b - a);
  return true;
}

bool Terrain::heightAt(float x, float y, float& height) const { return field(x, y, false, height); }

// Bilinear field inside a known chunk whose lower-left corner is (ox, oy); the caller guarantees (x, y)
// lies in it (up to rounding, clamped here).
inline float fieldIn(const std::vector<float>& h, const std::vector<float>& g, bool with_grass, float ox, float oy,
                     float x, float y) {
  const float gxf = std::clamp((x - ox) / Terrain::kCell, 0.0F, Terrain::kCells - 1e-3F);
  const float gyf = std::clamp((y - oy) / Terrain::kCell, 0.0F, Terrain::kCells - 1e-3F);
  const int i = static_cast<int>(gxf);
  const int j = static_cast<int>(gyf);
  const float fx = gxf - static_cast<float>(i);
  const float fy = gyf - static_cast<float>(j);
  const int k = j * kCorners + i;
  float v00 = h[k], v10 = h[k + 1], v01 = h[k + kCorners], v11 = h[k + kCorners + 1];
  if (with_grass) {
    v00 += g[k];
    v10 += g[k + 1];
    v01 += g[k + kCorners];
    v11 += g[k + kCorners + 1];
  }
  const float a = v00 + fx * (v10 - v00);
  const float b = v01 + fx * (v11 - v01);
  return a + fy * (b - a);
}

void Terrain::describe(const Eigen::Vector3f& p, GroundHit& hit) const {
  const int gx = static_cast<int>(std::floor(p.x() / kCell));
  const int gy = static_cast<int>(std::floor(p.y() / kCell));
  const int cx = floorDiv(gx, kCells);
  const int cy = floorDiv(gy, kCells);
  const Chunk* c = chunkAt(cx, cy);
  if (c == nullptr) return;
  const int i = gx - cx * kCells;
  const int j = gy - cy * kCells;
  hit.label = c->label[j * kCells + i];
  hit.reflectivity = c->reflectivity[j * kCells + i];
  const int k = j * kCorners + i;
  const float hx = 0.5F * ((c->height[k + 1] - c->height[k]) + (c->height[k + kCorners + 1] - c->height[k + kCorners]));
  const float hy = 0.5F * ((c->height[k + kCorners] - c->height[k]) + (c->height[k + kCorners + 1] - c->height[k + 1]));
  hit.normal = Eigen::Vector3f(-hx / kCell, -hy / kCell, 1.0F).normalized();
}

// 2D DDA over 2 m blocks; inside a block only the part of the ray below the block's top is searched,
// with steps of one cell and a secant refinement at the first sign change of z_ray - z_field.
bool Terrain::march(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_start, float tmax, bool with_grass,
                    float& t_hit) const {
  const Eigen::Vector3f s = o + t_start * d;
  int bx = static_cast<int>(std::floor(s.x() / kBlockSize));
  int by = static_cast<int>(std::floor(s.y() / kBlockSize));
  const int step_x = d.x() >= 0.0F ? 1 : -1;
  const int step_y = d.y() >= 0.0F ? 1 : -1;
  const float inv_x = std::fabs(d.x()) > 1e-9F ? 1.0F / d.x() : kInf;
  const float inv_y = std::fabs(d.y()) > 1e-9F ? 1.0F / d.y() : kInf;
  auto boundary_t = [&](int b, int step, float oc, float inv) {
    if (std::isinf(inv)) return kInf;
    const float edge = static_cast<float>(b + (step > 0 ? 1 : 0)) * kBlockSize;
    return (edge - oc) * inv;
  };
  float next_x = boundary_t(bx, step_x, o.x(), inv_x);
  float next_y = boundary_t(by, step_y, o.y(), inv_y);
  const float dt_x = std::isinf(inv_x) ? kInf : kBlockSize * std::fabs(inv_x);
  const float dt_y = std::isinf(inv_y) ? kInf : kBlockSize * std::fabs(inv_y);
  const float dxy = std::hypot(d.x(), d.y());
  const float fine_dt = std::min(kCell / std::max(dxy, 1e-6F), 0.25F);
  float ta = t_start;
  while (ta < tmax) {
    const float tb = std::min({next_x, next_y, tmax});
    const int cx = floorDiv(bx, kBlocksPerChunk);
    const int cy = floorDiv(by, kBlocksPerChunk);
    const Chunk* c = chunkAt(cx, cy);
    if (c != nullptr) {
      const int li = bx - cx * kBlocksPerChunk;
      const int lj = by - cy * kBlocksPerChunk;
      const float ox = static_cast<float>(cx) * kChunkSize;
      const float oy = static_cast<float>(cy) * kChunkSize;
      auto fieldAt = [&](float t) {
        return fieldIn(c->height, c->grass, with_grass, ox, oy, o.x() + t * d.x(), o.y() + t * d.y());
      };
      const float top = c->block_top[lj * kBlocksPerChunk + li];
      float t0 = ta;
      float t1 = tb;
      if (d.z() < 0.0F) {
        t0 = std::max(t0, (top - o.z()) / d.z());
      } else if (o.z() + ta * d.z() > top) {
        t0 = kInf;
      } else if (d.z() > 0.0F) {
        t1 = std::min(t1, (top - o.z()) / d.z());
      }
      if (t0 <= t1) {
        float fp = o.z() + t0 * d.z() - fieldAt(t0);
        if (fp <= 0.0F) {
          t_hit = t0;
          return true;
        }
        float tp = t0;
        while (tp < t1) {
          const float t = std::min(tp + fine_dt, t1);
          const float f = o.z() + t * d.z() - fieldAt(t);
          if (f <= 0.0F) {
            // Secant root, refined once on the side that keeps the bracket.
            float tr = tp + fp / (fp - f) * (t - tp);
            const float fr = o.z() + tr * d.z() - fieldAt(tr);
            if (fr > 0.0F)
              tr = tr + fr / (fr - f) * (t - tr);
            else
              tr = tp + fp / (fp - fr) * (tr - tp);
            t_hit = tr;
            return true;
          }
          tp = t;
          fp = f;
        }
      }
    }
    ta = tb;
    if (next_x < next_y) {
      bx += step_x;
      next_x += dt_x;
    } else {
      by += step_y;
      next_y += dt_y;
    }
  }
  return false;
}

bool Terrain::trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tmax, float grass_mfp, Rng& rng,
                    GroundHit& hit) const {
  float t_top = 0.0F;
  if (!march(origin, dir, 0.0F, tmax, true, t_top)) return false;
  const Eigen::Vector3f p_top = origin + t_top * dir;
  float soil = 0.0F;
  if (!heightAt(p_top.x(), p_top.y(), soil)) return false;
  hit.in_grass = false;
  if (p_top.z() - soil > 0.02F) {
    // Inside the grass layer: the ray stops after an exponential free path unless it reaches the soil.
    const float t_stop = t_top + static_cast<float>(rng.exponential(grass_mfp));
    const Eigen::Vector3f p = origin + t_stop * dir;
    float soil_here = 0.0F;
    if (t_stop <= tmax && heightAt(p.x(), p.y(), soil_here) && p.z() > soil_here) {
      hit.t = t_stop;
      describe(p, hit);
      // Blades face every way: a random normal keeps grass intensities noisy.
      hit.normal =
          Eigen::Vector3f(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()), 1.0F).normalized();
      hit.in_grass = true;
      return true;
    }
    float t_soil = 0.0F;
    if (!march(origin, dir, t_top, tmax, false, t_soil)) return false;
    hit.t = t_soil;
    describe(origin + t_soil * dir, hit);
    return true;
  }
  hit.t = t_top;
  describe(p_top, hit);
  return true;
}

}  // namespace swicp::sim
