#pragma once
// The ground: a chunked heightfield (0.25 m cells, 16 m chunks) with a grass layer on top and a class
// per cell. Chunks are filled by a scenario's GroundSource only where the sensor can see, so a 1 km
// route costs a corridor, not a square. Rays are marched over 2 m blocks whose maximum height lets
// most of each ray skip the fine search (a one-level "maximum mipmap").
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "swicp/sim/random.hpp"

namespace swicp::sim {

/// What a scenario provides: the ground of one chunk.
class GroundSource {
 public:
  virtual ~GroundSource() = default;
  /// Fills heights and grass-layer thickness at the (n+1)^2 corners and labels/reflectivities at the
  /// n^2 cells of the square whose lower-left corner is (x0, y0); corner (i, j) is at (x0+i*cell, y0+j*cell).
  virtual void fillChunk(double x0, double y0, double cell, int n, float* heights, float* grass, std::uint16_t* labels,
                         float* reflectivity) const = 0;
};

struct GroundHit {
  float t = 0.0F;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  std::uint16_t label = 0;
  float reflectivity = 0.2F;
  bool in_grass = false;  // returned from inside the grass layer, not the soil
};

class Terrain {
 public:
  static constexpr int kCells = 64;      // cells per chunk side
  static constexpr float kCell = 0.25F;  // m
  static constexpr int kBlockCells = 8;  // cells per acceleration block side (2 m)
  static constexpr float kChunkSize = kCells * kCell;

  /// Chunk coordinates of a world position.
  static std::pair<int, int> chunkOf(double x, double y);
  /// Builds the listed chunks (duplicates allowed) deterministically from `source`.
  void build(const GroundSource& source, std::vector<std::pair<int, int>> chunks);

  [[nodiscard]] std::size_t chunkCount() const { return chunks_.size(); }
  /// Soil height (without grass) at (x, y); false where no chunk was built.
  bool heightAt(float x, float y, float& height) const;
  /// First return of the ray along unit `dir` within (0, tmax]; grass is penetrated stochastically
  /// with mean free path `grass_mfp`.
  bool trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tmax, float grass_mfp, Rng& rng,
             GroundHit& hit) const;

 private:
  struct Chunk {
    std::vector<float> height;  // (kCells+1)^2 corners
    std::vector<float> grass;   // (kCells+1)^2 corners
    std::vector<std::uint16_t> label;
    std::vector<float> reflectivity;
    std::vector<float> block_top;  // max of height+grass per block
  };
  [[nodiscard]] const Chunk* chunkAt(int cx, int cy) const;
  /// Bilinear field at (x, y): soil height, plus the grass layer when `with_grass`.
  bool field(float x, float y, bool with_grass, float& value) const;
  bool march(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_start, float tmax, bool with_grass,
             float& t_hit) const;
  void describe(const Eigen::Vector3f& p, GroundHit& hit) const;

  int cx0_ = 0;
  int cy0_ = 0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<int> index_;  // nx_*ny_, -1 = no chunk
  std::vector<std::unique_ptr<Chunk>> chunks_;
};

}  // namespace swicp::sim
