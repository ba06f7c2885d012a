#pragma once
// The simulated world: terrain plus static primitives bucketed in a uniform 2D grid (walked with a DDA
// only up to the ground hit), plus the moving agents of the current instant bucketed by azimuth.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "swicp/sim/primitive.hpp"
#include "swicp/sim/random.hpp"
#include "swicp/sim/terrain.hpp"

namespace swicp::sim {

struct SurfaceHit {
  float t = 0.0F;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  std::uint16_t label = 0;
  std::uint16_t instance = 0;
  float reflectivity = 0.2F;
  bool soft = false;  // foliage or grass: a return from inside a volume
};

/// Moving primitives at one instant, indexed by azimuth around the sensor so a ray tests only the few
/// agents in its direction.
class DynamicScene {
 public:
  void build(std::vector<Primitive> primitives, const Eigen::Vector3f& sensor);
  [[nodiscard]] const std::vector<Primitive>& primitives() const { return primitives_; }
  /// Indices of the primitives that may be hit by a ray with this world-frame direction.
  void candidates(const Eigen::Vector3f& dir, const std::uint32_t*& begin, const std::uint32_t*& end) const;

 private:
  static constexpr int kBins = 360;
  std::vector<Primitive> primitives_;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> items_;
};

/// Per-caller scratch memory (mailbox stamps), so one World can be traced without mutation.
struct TraceScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t ray = 0;
};

class World {
 public:
  World() = default;
  World(Terrain terrain, std::vector<Primitive> statics, float grass_mfp);

  [[nodiscard]] const Terrain& terrain() const { return terrain_; }
  [[nodiscard]] const std::vector<Primitive>& statics() const { return statics_; }

  /// Nearest return along unit `dir` within tmax at sweep time `time` (drives wind sway).
  bool trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tmax, double time,
             const DynamicScene& dynamic, Rng& rng, TraceScratch& scratch, SurfaceHit& hit) const;

 private:
  void buildGrid();
  void testStatic(std::uint32_t index, const Eigen::Vector3f& o, const Eigen::Vector3f& d, double time, Rng& rng,
                  SurfaceHit& best) const;

  Terrain terrain_;
  std::vector<Primitive> statics_;
  float grass_mfp_ = 0.3F;
  float cell_ = 2.5F;
  float x0_ = 0.0F;
  float y0_ = 0.0F;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> items_;
};

/// Resolves a ray entering a primitive: solids stop it, foliage after a random free path, porous
/// surfaces only outside their world-fixed holes. Updates `best` when nearer; true when it did.
bool resolveHit(const Primitive& p, const Interval& in, const Eigen::Vector3f& o, const Eigen::Vector3f& d, Rng& rng,
                SurfaceHit& best);

}  // namespace swicp::sim
