// swicp::io::readKittiBin / readKittiBinAllRecords on arbitrary bytes, plus the writer round trip.
#include <cmath>
#include <cstring>

#include "registry.hpp"
#include "swicp/io/scan_io.hpp"
#include "temp_input.hpp"

namespace swicp::fuzz {

namespace {

bool finitePoint(const ScanPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
}

bool sameBits(const ScanPoint& a, const ScanPoint& b) {
  return std::memcmp(&a.x, &b.x, sizeof(float)) == 0 && std::memcmp(&a.y, &b.y, sizeof(float)) == 0 &&
         std::memcmp(&a.z, &b.z, sizeof(float)) == 0 && std::memcmp(&a.intensity, &b.intensity, sizeof(float)) == 0;
}

void checkScan(const io::Scan& scan, const io::ReadStats& stats, std::size_t input_size) {
  require(input_size > 0 && input_size % 16 == 0, "accepted a size that is not a positive multiple of 16");
  require(stats.points_in_file == input_size / 16, "points_in_file is not size / 16");
  require(scan.size() + stats.non_finite_dropped == stats.points_in_file, "kept + dropped != points in file");
  require(!scan.empty(), "accepted a scan without a finite point");
  require(scan.width == scan.size() && scan.height == 1 && scan.is_dense, "cloud shape not width x 1, dense");
  for (const auto& p : scan) {
    require(finitePoint(p), "a non-finite point left the reader");
    require(p.label == 0 && p.probability == 1.0F && p.time == 0.0F, "defaults for label/probability/time not set");
  }
}

void runKittiBin(Bytes input) {
  const auto path = writeTempInput(input, "scan.bin");
  io::ReadStats stats;
  const io::Scan scan = io::readKittiBin(path, &stats);
  checkScan(scan, stats, input.size());

  // All-records reading keeps every record, in order; dropping gives the same cloud.
  io::Scan all = io::readKittiBinAllRecords(path);
  require(all.size() == stats.points_in_file, "readKittiBinAllRecords lost records");
  io::ReadStats drop_stats;
  io::dropNonFinite(all, &drop_stats);
  require(all.size() == scan.size() && drop_stats.non_finite_dropped == stats.non_finite_dropped,
          "dropNonFinite disagrees with readKittiBin");

  // Writing what was read and reading it back is bit-exact.
  const auto copy = writeTempInput({}, "copy.bin");
  io::writeKittiBin(copy, scan);
  const io::Scan again = io::readKittiBin(copy);
  require(again.size() == scan.size(), "round trip changed the point count");
  for (std::size_t i = 0; i < scan.size(); ++i) require(sameBits(scan[i], again[i]), "round trip changed a point");
}

const bool registered = registerHarness("kitti_bin", &runKittiBin);

}  // namespace

}  // namespace swicp::fuzz
