#include "swicp/odometry/azimuth_times.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace swicp::odometry {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Neighbours within one ring share their elevation; the next ring is at least ~0.3 deg away.
constexpr double kSameRing = 0.05 * std::numbers::pi / 180.0;
// Returns this close to the start azimuth (fraction of a revolution either side) may be the sweep's
// first or its last: beams fire with azimuth offsets of a few degrees, and ring-major files start every
// ring there again.
constexpr double kSeam = 0.05;

double azimuthOf(const ScanPoint& p) { return std::atan2(double(p.y), double(p.x)); }
double elevationOf(const ScanPoint& p) { return std::atan2(double(p.z), std::hypot(double(p.x), double(p.y))); }

/// +1 or -1: the way the azimuth turns along the file's point order. The wrapped steps between
/// consecutive returns telescope to the sweep's winding (-2 pi per revolution when clockwise), whatever
/// the beams' azimuth offsets within a column or the jumps between rings.
double turningSense(const std::vector<double>& azimuth) {
  double turned = 0.0;
  for (std::size_t i = 1; i < azimuth.size(); ++i) turned += std::remainder(azimuth[i] - azimuth[i - 1], kTwoPi);
  return turned < 0.0 ? -1.0 : 1.0;
}

/// How the file is laid out: ring-major when most neighbours share their elevation; then `ring_begins`
/// marks each return that starts a ring (the elevation changes at it and stays after it).
struct Layout {
  bool ring_major = false;
  std::vector<bool> ring_begins;
};

Layout layoutOf(const Cloud& scan) {
  const std::size_t n = scan.size();
  std::vector<double> elevation(n);
  for (std::size_t i = 0; i < n; ++i) elevation[i] = elevationOf(scan[i]);
  auto same_ring = [&](std::size_t i) { return std::fabs(elevation[i] - elevation[i - 1]) < kSameRing; };
  Layout layout;
  std::size_t ring_pairs = 0;
  for (std::size_t i = 1; i < n; ++i) ring_pairs += same_ring(i) ? 1 : 0;
  layout.ring_major = 2 * ring_pairs >= n;
  if (!layout.ring_major) return layout;
  layout.ring_begins.assign(n, false);
  layout.ring_begins[0] = true;
  for (std::size_t i = 1; i + 1 < n; ++i) layout.ring_begins[i] = !same_ring(i) && same_ring(i + 1);
  return layout;
}

/// The azimuth at which the sweep starts: a column-major file's first return; in a ring-major file the
/// azimuth where most rings begin (its first ring may be sky at the start).
double sweepStart(const std::vector<double>& azimuth, const Layout& layout) {
  if (!layout.ring_major) return azimuth.front();
  constexpr int kBins = 360;
  std::vector<int> begins(kBins, 0);
  std::vector<std::size_t> first_in_bin(kBins, azimuth.size());
  for (std::size_t i = 0; i < azimuth.size(); ++i) {
    if (!layout.ring_begins[i]) continue;
    const auto b = static_cast<std::size_t>(
        std::clamp(static_cast<int>(std::floor((azimuth[i] + std::numbers::pi) / kTwoPi * kBins)), 0, kBins - 1));
    ++begins[b];
    if (first_in_bin[b] == azimuth.size()) first_in_bin[b] = i;
  }
  const auto best = static_cast<std::size_t>(std::max_element(begins.begin(), begins.end()) - begins.begin());
  return azimuth[first_in_bin[best]];
}

bool nearSeam(double fraction) { return fraction < kSeam || fraction > 1.0 - kSeam; }

/// Moves a seam return to the sweep's start (fraction 0 when it lies just before the start azimuth) or
/// end (1 when just after it).
void placeOnSeam(double& fraction, bool at_start) {
  if (at_start && fraction > 0.5) fraction = 0.0;
  if (!at_start && fraction < 0.5) fraction = 1.0;
}

/// Ring-major: a seam return is at the start when no return of its ring inside the sweep came before it.
void resolveSeamByRing(std::vector<double>& fraction, const Layout& layout) {
  bool inside_seen = false;
  for (std::size_t i = 0; i < fraction.size(); ++i) {
    if (layout.ring_begins[i]) inside_seen = false;
    if (nearSeam(fraction[i])) {
      placeOnSeam(fraction[i], !inside_seen);
    } else {
      inside_seen = true;
    }
  }
}

/// Column-major: file order is firing order, so the nearest return inside the sweep in file order says
/// whether a seam return belongs to the first columns or the last (a tie is the seam itself: start).
void resolveSeamByOrder(std::vector<double>& fraction) {
  const std::size_t n = fraction.size();
  constexpr auto kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> before(n, kNone);
  std::size_t last = kNone;
  for (std::size_t i = 0; i < n; ++i) {
    before[i] = last;
    if (!nearSeam(fraction[i])) last = i;
  }
  std::size_t next = kNone;
  for (std::size_t i = n; i-- > 0;) {
    if (!nearSeam(fraction[i])) {
      next = i;
      continue;
    }
    const std::size_t gap_before = before[i] == kNone ? kNone : i - before[i];
    const std::size_t gap_after = next == kNone ? kNone : next - i;
    const std::size_t nearest = gap_after <= gap_before ? next : before[i];
    placeOnSeam(fraction[i], nearest == kNone || fraction[nearest] < 0.5);
  }
}

}  // namespace

void assignAzimuthTimes(Cloud& scan, double sweep) {
  if (scan.empty() || !(sweep > 0.0)) return;
  // Each return's azimuth once: the sense, the start and the fractions all read it.
  std::vector<double> azimuth(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) azimuth[i] = azimuthOf(scan[i]);
  const Layout layout = layoutOf(scan);
  const double sense = turningSense(azimuth);
  const double start = sweepStart(azimuth, layout);
  std::vector<double> fraction(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    double turned = std::fmod(sense * (azimuth[i] - start), kTwoPi);
    if (turned < 0.0) turned += kTwoPi;
    fraction[i] = turned / kTwoPi;
  }
  if (layout.ring_major) {
    resolveSeamByRing(fraction, layout);
  } else {
    resolveSeamByOrder(fraction);
  }
  for (std::size_t i = 0; i < scan.size(); ++i) scan[i].time = static_cast<float>(sweep * fraction[i]);
}

}  // namespace swicp::odometry
