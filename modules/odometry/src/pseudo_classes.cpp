#include "swicp/odometry/pseudo_classes.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <string_view>
#include <utility>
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
// The change test looks at what could be a road user: above the ground, below a bus roof.
constexpr double kMaxRoadUserHeight = 4.0;
// An earlier ray must pass a point by this much (m, and share of its range) to call its place empty: more
// than the prediction's error and the range noise, less than a car's length.
constexpr double kMinClearance = 1.0;
constexpr double kClearanceShare = 0.05;
// Above this share of the tested points, the change is the prediction's error, not the world's.
constexpr double kMaxChangedShare = 0.25;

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

/// The occupied cells of a cloud numbered in first-seen order, and each point's cell number: one hash
/// look-up per point, after which per-cell data lives in plain vectors.
struct CellIndex {
  map::VoxelTable<std::uint32_t> number;  // cell -> its number
  std::vector<map::VoxelKey> keys;        // number -> cell
  std::vector<std::uint32_t> of_point;    // point -> its cell's number
};

template <typename KeyOf>
CellIndex indexCells(const Cloud& points, KeyOf&& key_of) {
  CellIndex cells;
  cells.number.reserve(points.size());  // at most one cell per point: no rehash on the way
  cells.of_point.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const map::VoxelKey key = key_of(points[i]);
    const std::size_t before = cells.number.size();
    std::uint32_t& number = cells.number[key];
    if (cells.number.size() != before) {  // a new cell
      number = static_cast<std::uint32_t>(cells.keys.size());
      cells.keys.push_back(key);
    }
    cells.of_point[i] = number;
  }
  return cells;
}

/// The occupied cells of each column (cells sharing x and y), ascending in z: a cell's 3 x 3 x 3 block
/// is then 9 column look-ups instead of 27 cell look-ups, most of which found nothing.
struct Columns {
  map::VoxelTable<std::uint32_t> number;  // (x, y, 0) -> its column
  std::vector<std::uint32_t> begin;       // column c's cells: cells[begin[c], begin[c + 1])
  std::vector<std::uint32_t> cells;       // cell numbers
};

Columns columnsOf(const CellIndex& index) {
  Columns out;
  // Sorted by (x, y, z), the cells of a column are one run, ascending in z.
  out.cells.resize(index.keys.size());
  std::iota(out.cells.begin(), out.cells.end(), 0U);
  std::sort(out.cells.begin(), out.cells.end(),
            [&](std::uint32_t a, std::uint32_t b) { return index.keys[a] < index.keys[b]; });
  for (std::uint32_t j = 0; j < out.cells.size(); ++j) {
    const map::VoxelKey& k = index.keys[out.cells[j]];
    if (j > 0 && k.x == index.keys[out.cells[j - 1]].x && k.y == index.keys[out.cells[j - 1]].y) continue;
    out.number[{k.x, k.y, 0}] = static_cast<std::uint32_t>(out.begin.size());
    out.begin.push_back(j);
  }
  out.begin.push_back(static_cast<std::uint32_t>(out.cells.size()));
  return out;
}

/// Cell c's 3 x 3 x 3 block merged in the order (dx, dy, dz) each ascending, so that the sums are
/// formed in one fixed order.
Moments blockAround(std::size_t c, const CellIndex& index, const Columns& columns,
                    const std::vector<Moments>& moments) {
  Moments block;
  const map::VoxelKey& k = index.keys[c];
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      const std::uint32_t* column = columns.number.find({k.x + dx, k.y + dy, 0});
      if (column == nullptr) continue;
      for (std::uint32_t j = columns.begin[*column]; j < columns.begin[*column + 1]; ++j) {
        const std::uint32_t n = columns.cells[j];
        const std::int32_t z = index.keys[n].z;
        if (z > k.z + 1) break;
        if (z >= k.z - 1) block.merge(moments[n]);
      }
    }
  }
  return block;
}

/// Height of the local ground under every point.
std::vector<double> groundHeights(const Cloud& points, double cell) {
  const double inverse = 1.0 / cell;
  const CellIndex columns = indexCells(points, [&](const ScanPoint& p) { return columnOf(p, inverse); });
  std::vector<float> lowest(columns.keys.size(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < points.size(); ++i) {
    lowest[columns.of_point[i]] = std::min(lowest[columns.of_point[i]], points[i].z);
  }
  // Lowest return seen per column, then bounded by the neighbours' ground plus the slope allowance.
  std::vector<float> ground(lowest);
  for (std::size_t c = 0; c < columns.keys.size(); ++c) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::uint32_t* n = columns.number.find({columns.keys[c].x + dx, columns.keys[c].y + dy, 0});
        if (n != nullptr) ground[c] = std::min(ground[c], lowest[*n] + static_cast<float>(kMaxGroundSlope * cell));
      }
    }
  }
  std::vector<double> heights(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    heights[i] = static_cast<double>(points[i].z) - static_cast<double>(ground[columns.of_point[i]]);
  }
  return heights;
}

/// The shape of a block of points; only its neighbour count when it has too few for a covariance.
LocalGeometry shapeOf(const Moments& block) {
  LocalGeometry g;
  g.neighbours = block.count;
  if (block.count < kMinNeighbours) return g;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(block.covariance());                      // closed form: a tenth of the iterative solver's time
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

std::uint32_t pickDynamicClass(const LabelMap& labels) {
  // A moving class first: dynamic_filter's default set ("moving") is the ontology's moving classes.
  for (const bool moving : {true, false}) {
    for (const ClassInfo& c : labels.classes()) {
      if (c.category == Category::dynamic && c.moving == moving) return c.id;
    }
  }
  return labels.unlabeledId();
}

bool isGround(PseudoClass c) { return c == PseudoClass::smooth_ground || c == PseudoClass::rough_ground; }

/// Height (m) below which a point counts as lying on the ground: a coarse subsample's lowest return per
/// cell sits lower, so it scales with the spacing.
double nearGroundHeight(double spacing) { return std::max(0.3, 0.5 * spacing); }

}  // namespace

PseudoLabel decide(const LocalGeometry& g, double spacing) {
  if (g.neighbours < kMinNeighbours) return {PseudoClass::unknown, 0.5F};
  // "Near the ground" and "smooth" scale with the spacing: a 0.8 m subsample of a road undulates more
  // within one neighbourhood than a 0.1 m one, and its lowest return per cell sits lower.
  const double near_ground = nearGroundHeight(spacing);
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
  set(PseudoClass::changed, pickDynamicClass(labels));
  set(PseudoClass::unknown, labels.unlabeledId());
}

std::vector<LocalGeometry> PseudoClassifier::describe(const Cloud& points, double spacing) {
  std::vector<LocalGeometry> out(points.size());
  if (points.empty() || !(spacing > 0.0)) return out;
  // First and second moments per cell, then one covariance per occupied cell from its 3 x 3 x 3 block:
  // every point of a cell shares its shape. A per-point radius search cost a third of a KITTI frame.
  const double inverse = 1.0 / (kCellInSpacings * spacing);
  const CellIndex cells = indexCells(points, [&](const ScanPoint& p) { return cellOf(p, inverse); });
  std::vector<Moments> moments(cells.keys.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    moments[cells.of_point[i]].add(points[i].getVector3fMap().cast<double>());
  const Columns columns = columnsOf(cells);
  std::vector<LocalGeometry> shapes(moments.size());
  for (std::size_t c = 0; c < moments.size(); ++c) shapes[c] = shapeOf(blockAround(c, cells, columns, moments));
  const std::vector<double> heights = groundHeights(points, std::clamp(kGroundCellInSpacings * spacing, 1.0, 4.0));
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = shapes[cells.of_point[i]];
    out[i].height_above_ground = heights[i];
  }
  return out;
}

ChangeCount PseudoClassifier::classify(Cloud& points, double spacing, const ChangeView& view) const {
  const std::vector<LocalGeometry> geometry = describe(points, spacing);
  std::vector<PseudoLabel> labels(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) labels[i] = decide(geometry[i], spacing);
  const ChangeCount changes = markChanges(points, geometry, spacing, view, labels);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].label = classId(labels[i].pseudo_class);
    points[i].probability = labels[i].probability;
  }
  return changes;
}

ChangeCount PseudoClassifier::markChanges(const Cloud& points, const std::vector<LocalGeometry>& geometry,
                                          double spacing, const ChangeView& view, std::vector<PseudoLabel>& labels) {
  ChangeCount count;
  if (view.past == nullptr) return count;
  const double near_ground = nearGroundHeight(spacing);
  std::vector<std::pair<std::size_t, double>> changed;  // point, clearances past the first (the margin)
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double height = geometry[i].height_above_ground;
    if (isGround(labels[i].pseudo_class) || height < near_ground || height > kMaxRoadUserHeight) continue;
    ++count.tested;
    const Eigen::Vector3d world = view.sensor_pose * points[i].getVector3fMap().cast<double>();
    const auto look = view.past->look(world);
    if (!look) continue;
    const double clearance = std::max(kMinClearance, kClearanceShare * look->point_range);
    const double passed = static_cast<double>(look->nearest_return - look->point_range);
    if (passed > clearance) changed.emplace_back(i, passed / clearance - 1.0);
  }
  if (static_cast<double>(changed.size()) > kMaxChangedShare * static_cast<double>(count.tested)) {
    count.trusted = false;
    return count;
  }
  for (const auto& [i, margin] : changed) labels[i] = {PseudoClass::changed, confidence(margin)};
  count.changed = changed.size();
  return count;
}

bool hasLabels(const Cloud& scan) {
  return std::any_of(scan.begin(), scan.end(), [](const ScanPoint& p) { return semanticId(p.label) != 0; });
}

}  // namespace swicp::odometry
