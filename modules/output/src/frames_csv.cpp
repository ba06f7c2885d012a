#include "swicp/output/frames_csv.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace swicp::output {

using odometry::ElevationBiasEstimate;
using odometry::FrameResult;

void FramesCsvWriter::open(const std::filesystem::path& file, std::vector<std::string> state_names) {
  out_.open(file);
  state_names_ = std::move(state_names);
  std::ostringstream header;
  header << "frame,points_in,points_used,correspondences,iterations";
  for (const auto name : kCategoryNames) header << ",weight_" << name;
  header << ",runtime_ms,fallback,fallback_reason,degenerate,map_reset,threshold_m,rms_residual_m,eigen_ratio,cpu_ms,"
            "recovered,hypothesis,elevation_applied_deg,elevation_estimate_deg,elevation_sigma_deg,elevation_spread_"
            "deg,elevation_pairs,translation_sigma_m,registration_voxel_m";
  for (const auto& name : state_names_) header << ',' << name;
  out_.append(header.str());
}

void FramesCsvWriter::append(const FrameResult& r) {
  const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  std::ostringstream row;
  row << r.frame << ',' << r.points_in << ',' << r.points_used << ',' << r.correspondences << ',' << r.iterations;
  row << std::setprecision(6);
  for (const double mass : r.category_weight_mass) row << ',' << finite(mass);
  row << ',' << std::fixed << std::setprecision(3) << finite(r.runtime_ms) << std::defaultfloat << ','
      << (r.fallback ? 1 : 0) << ',' << fallbackReasonName(r.reason) << ',' << (r.degenerate ? 1 : 0) << ','
      << (r.map_reset ? 1 : 0) << ',' << std::setprecision(6) << finite(r.threshold) << ',' << finite(r.rms_residual)
      << ',' << finite(r.eigen_ratio) << ',' << std::fixed << std::setprecision(3) << finite(r.cpu_ms) << ','
      << (r.recovered ? 1 : 0) << ',' << r.hypothesis << std::defaultfloat << std::setprecision(6);
  const ElevationBiasEstimate& e = r.elevation;
  row << ',' << finite(e.applied_deg) << ',' << finite(e.estimate_deg) << ',' << finite(e.sigma_deg) << ','
      << finite(e.spread_deg) << ',' << e.pairs;
  row << ',' << r.translation_sigma << ',' << r.registration_voxel;  // sigma: inf where a direction is free
  // The state columns by name: a value the frame did not report leaves its cell empty.
  for (const auto& name : state_names_) {
    row << ',';
    const auto it = std::find_if(r.weight_state.begin(), r.weight_state.end(),
                                 [&](const auto& entry) { return entry.first == name; });
    if (it != r.weight_state.end() && std::isfinite(it->second)) row << it->second;
  }
  out_.append(row.str());  // whole rows only, even when the disk fills up
}

}  // namespace swicp::output
