#include "swicp/odometry/pseudo_classes.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "swicp/map/voxel_table.hpp"

namespace swicp::odometry {

namespace {

// Neighbourhoods are blocks of 3 x 3 x 3 cells of 1.25 point spacings (3.75 spacings wide): about 15
// points on a surface, enough for a stable covariance, small enough that a pole 3 spacings from a
// wall keeps its own shape.
constexpr double kCellInSpacings = 1.25;
constexpr int kMinNeighbours = 5;
// The ground grid: cells of 4 spacings (1-4 m), each lowered to its neighbours' ground plus a 30 %
// slope so a cell that saw only a wall or a canopy does not become ground.
constexpr double kGroundCellInSpacings = 4.0;
constexpr double kMaxGroundSlope = 0.3;

/// Count, sum and sum of outer products of a set of points: sets merge by adding.
struct Moments {
  int count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& p) {
    ++count;
    sum += p;
    outer += p * p.transpose();
  }
  void merge(const Moments& other) {
    count += other.count;
    sum += other.sum;
    outer += other.outer;
  }
  [[nodiscard]] Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d mean = sum / count;
    return outer / count - mean * mean.transpose();
  }
};

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

/// 0.55 for a decision at its threshold, 0.95 for a clear one: never certain, never below a coin flip.
float confidence(double margin) { return static_cast<float>(0.55 + 0.4 * clamp01(margin)); }

map::VoxelKey cellOf(const ScanPoint& p, double inverse_cell) {
  return map::voxelOf(p.x, p.y, p.z, static_cast<float>(inverse_cell));
}

map::VoxelKey columnOf(const ScanPoint& p, double inverse_cell) {
  map::VoxelKey k = cellOf(p, inverse_cell);
  k.z = 0;
  return k;
}

/// Height of the local ground under every point.
std::vector<double> groundHeights(const Cloud& points, double cell) {
  const double inverse = 1.0 / cell;
  struct Lowest {
    float z = std::numeric_limits<float>::infinity();
  };
  map::VoxelTable<Lowest> lowest;
  for (const ScanPoint& p : points) {
    float& z = lowest[columnOf(p, inverse)].z;
    z = std::min(z, p.z);
  }
  // Lowest return seen per column, then bounded by the neighbours' ground plus the slope allowance.
  map::VoxelTable<float> ground;
  for (const auto& item : lowest) {
    float g = item.second.z;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const Lowest* n = lowest.find({item.first.x + dx, item.first.y + dy, 0});
        if (n != nullptr) g = std::min(g, n->z + static_cast<float>(kMaxGroundSlope * cell));
      }
    }
    ground[item.first] = g;
  }
  std::vector<double> heights(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    heights[i] = static_cast<double>(points[i].z) - static_cast<double>(*ground.find(columnOf(points[i], inverse)));
  }
  return heights;
}

LocalGeometry shapeOf(const Eigen::Matrix3d& covariance, int neighbours) {
  LocalGeometry g;
  g.neighbours = neighbours;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);                              // closed form: a tenth of the iterative solver's time
  const Eigen::Vector3d l = solver.eigenvalues().cwiseMax(0.0);  // ascending
  if (!(l(2) > 0.0)) return g;
  g.linearity = (l(2) - l(1)) / l(2);
  g.planarity = (l(1) - l(0)) / l(2);
  g.scatter = l(0) / l(2);
  g.roughness = std::sqrt(l(0));
  g.normal_vertical = std::abs(solver.eigenvectors().col(0).z());
  g.axis_vertical = std::abs(solver.eigenvectors().col(2).z());
  return g;
}

std::uint32_t pickClass(const LabelMap& labels, std::initializer_list<std::string_view> preferred, Category category) {
  for (const std::string_view name : preferred) {
    if (const ClassInfo* c = labels.byName(name); c != nullptr && !c->moving) return c->id;
  }
  for (const ClassInfo& c : labels.classes()) {
    if (c.category == category && !c.moving) return c.id;
  }
  return labels.unlabeledId();
}

}  // namespace

std::string_view pseudoClassName(PseudoClass c) {
  static constexpr std::array<std::string_view, kPseudoClassCount> names = {
      "smooth_ground", "rough_ground", "structure", "pole", "scatter", "unknown"};
  return names[static_cast<std::size_t>(c)];
}

PseudoLabel decide(const LocalGeometry& g, double spacing) {
  if (g.neighbours < kMinNeighbours) return {PseudoClass::unknown, 0.5F};
  // "Near the ground" and "smooth" scale with the spacing: a 0.8 m subsample of a road undulates more
  // within one neighbourhood than a 0.1 m one, and its lowest return per cell sits lower.
  const double near_ground = std::max(0.3, 0.5 * spacing);
  const double smooth = std::max(0.03, 0.05 * spacing);
  const bool near = g.height_above_ground < near_ground;
  if (near && g.normal_vertical > 0.85) {
    const PseudoClass kind = g.roughness < smooth ? PseudoClass::smooth_ground : PseudoClass::rough_ground;
    return {kind, confidence((g.normal_vertical - 0.85) / 0.15)};
  }
  if (g.linearity > 0.65 && g.axis_vertical > 0.8) return {PseudoClass::pole, confidence((g.linearity - 0.65) / 0.35)};
  if (g.planarity > 0.45 && g.normal_vertical < 0.5) {
    return {PseudoClass::structure, confidence((g.planarity - 0.45) / 0.55)};
  }
  // Roofs, ceilings, canopies of concrete: flat and well above the ground.
  if (g.planarity > 0.45 && g.height_above_ground > 2.5) {
    return {PseudoClass::structure, confidence((g.planarity - 0.45) / 0.55)};
  }
  if (g.scatter > 0.1) return {PseudoClass::scatter, confidence((g.scatter - 0.1) / 0.2)};
  if (near && g.planarity > 0.45) return {PseudoClass::rough_ground, confidence((g.planarity - 0.45) / 0.55)};
  return {PseudoClass::unknown, 0.5F};
}

PseudoClassifier::PseudoClassifier(const LabelMap& labels) {
  const auto set = [&](PseudoClass c, std::uint32_t id) { ids_[static_cast<std::size_t>(c)] = id; };
  set(PseudoClass::smooth_ground, pickClass(labels, {"road", "asphalt"}, Category::road));
  set(PseudoClass::rough_ground, pickClass(labels, {"terrain", "dirt"}, Category::ground));
  set(PseudoClass::structure, pickClass(labels, {"building"}, Category::structure));
  set(PseudoClass::pole, pickClass(labels, {"pole"}, Category::structure));
  set(PseudoClass::scatter, pickClass(labels, {"vegetation", "bush"}, Category::vegetation));
  set(PseudoClass::unknown, labels.unlabeledId());
}

std::vector<LocalGeometry> PseudoClassifier::describe(const Cloud& points, double spacing) {
  std::vector<LocalGeometry> out(points.size());
  if (points.empty() || !(spacing > 0.0)) return out;
  // First and second moments per cell, then one covariance per occupied cell from its 3 x 3 x 3 block:
  // every point of a cell shares its shape. A per-point radius search cost a third of a KITTI frame.
  const double inverse = 1.0 / (kCellInSpacings * spacing);
  map::VoxelTable<std::uint32_t> cell_index;  // cell -> index into `moments`
  std::vector<Moments> moments;
  std::vector<map::VoxelKey> keys;
  std::vector<std::uint32_t> cell_of_point(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const map::VoxelKey key = cellOf(points[i], inverse);
    const std::size_t before = cell_index.size();
    std::uint32_t& index = cell_index[key];
    if (cell_index.size() != before) {  // a new cell
      index = static_cast<std::uint32_t>(moments.size());
      moments.emplace_back();
      keys.push_back(key);
    }
    moments[index].add(points[i].getVector3fMap().cast<double>());
    cell_of_point[i] = index;
  }
  std::vector<LocalGeometry> shapes(moments.size());
  for (std::size_t c = 0; c < moments.size(); ++c) {
    Moments block;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t* n = cell_index.find({keys[c].x + dx, keys[c].y + dy, keys[c].z + dz});
          if (n != nullptr) block.merge(moments[*n]);
        }
      }
    }
    shapes[c].neighbours = block.count;
    if (block.count >= kMinNeighbours) shapes[c] = shapeOf(block.covariance(), block.count);
  }
  const std::vector<double> heights = groundHeights(points, std::clamp(kGroundCellInSpacings * spacing, 1.0, 4.0));
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = shapes[cell_of_point[i]];
    out[i].height_above_ground = heights[i];
  }
  return out;
}

void PseudoClassifier::classify(Cloud& points, double spacing) const {
  const std::vector<LocalGeometry> geometry = describe(points, spacing);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PseudoLabel label = decide(geometry[i], spacing);
    points[i].label = classId(label.pseudo_class);
    points[i].probability = label.probability;
  }
}

bool hasLabels(const Cloud& scan) {
  return std::any_of(scan.begin(), scan.end(), [](const ScanPoint& p) { return semanticId(p.label) != 0; });
}

}  // namespace swicp::odometry
