#include "swicp/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "swicp/core/error.hpp"

namespace swicp::eval {
namespace {

std::string fixed(double value, int decimals) {
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*f", decimals, std::isfinite(value) ? value : 0.0);
  return buffer.data();
}

std::string padLeft(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : std::string(width - text.size(), ' ') + text;
}

void appendKittiTable(std::ostringstream& out, const KittiMetric& kitti) {
  out << "KITTI odometry metric (devkit: segments of 100..800 m, first frame every 10th)\n";
  if (!kitti.has_segments) {
    out << "  no segment >= 100 m: the ground-truth path is too short for the KITTI metric\n";
    return;
  }
  out << "  segments      " << kitti.segment_count << '\n';
  out << "  translation   " << fixed(kitti.translation_percent, 4) << " %\n";
  out << "  rotation      " << fixed(kitti.rotation_deg_per_100m, 4) << " deg/100 m\n";
  out << "  length [m]  segments  translation [%]  rotation [deg/100 m]\n";
  for (const auto& row : kitti.per_length) {
    const bool any = row.segment_count > 0;
    out << "  " << padLeft(fixed(row.length_m, 0), 10) << "  " << padLeft(std::to_string(row.segment_count), 8) << "  "
        << padLeft(any ? fixed(row.translation_percent, 4) : "-", 15) << "  "
        << padLeft(any ? fixed(row.rotation_deg_per_100m, 4) : "-", 20) << '\n';
  }
}

void appendStatsRow(std::ostringstream& out, const std::string& name, const ErrorStats& s, const std::string& unit,
                    int decimals) {
  out << "  " << name << " rmse " << fixed(s.rmse, decimals) << ", mean " << fixed(s.mean, decimals) << ", median "
      << fixed(s.median, decimals) << ", max " << fixed(s.max, decimals) << ' ' << unit << '\n';
}

std::string jsonStats(const ErrorStats& s) {
  const bool any = s.count > 0;
  auto value = [any](double v) { return any ? jsonNumber(v) : std::string("null"); };
  return "{\"count\": " + std::to_string(s.count) + ", \"rmse\": " + value(s.rmse) + ", \"mean\": " + value(s.mean) +
         ", \"median\": " + value(s.median) + ", \"max\": " + value(s.max) + "}";
}

std::string jsonKitti(const KittiMetric& k) {
  auto value = [&k](double v) { return k.has_segments ? jsonNumber(v) : std::string("null"); };
  std::string out =
      "{\n    \"has_segments\": " + std::string(k.has_segments ? "true" : "false") +
      ",\n    \"message\": " + (k.has_segments ? std::string("null") : jsonString("no segment >= 100 m")) +
      ",\n    \"segment_count\": " + std::to_string(k.segment_count) +
      ",\n    \"translation_percent\": " + value(k.translation_percent) +
      ",\n    \"rotation_deg_per_100m\": " + value(k.rotation_deg_per_100m) + ",\n    \"per_length\": [";
  for (std::size_t i = 0; i < k.per_length.size(); ++i) {
    const auto& row = k.per_length[i];
    const bool any = row.segment_count > 0;
    out += std::string(i == 0 ? "\n" : ",\n") + "      {\"length_m\": " + jsonNumber(row.length_m) +
           ", \"segment_count\": " + std::to_string(row.segment_count) +
           ", \"translation_percent\": " + (any ? jsonNumber(row.translation_percent) : "null") +
           ", \"rotation_deg_per_100m\": " + (any ? jsonNumber(row.rotation_deg_per_100m) : "null") + "}";
  }
  return out + "\n    ]\n  }";
}

}  // namespace

EvaluationReport evaluate(const Trajectory& gt, const Trajectory& est) {
  EvaluationReport report;
  report.kitti = evaluateKitti(gt, est);
  report.rpe = relativePoseError(gt, est);
  report.ate = absoluteTrajectoryError(gt, est);
  report.pose_count = gt.size();
  report.path_length_m = pathLength(gt);
  return report;
}

std::string formatTable(const EvaluationReport& r) {
  std::ostringstream out;
  out << "ground truth  " << r.gt_file << '\n';
  out << "estimate      " << r.est_file << " (" << r.est_frame << " frame)\n";
  out << "poses         " << r.pose_count << ", ground-truth path " << fixed(r.path_length_m, 2) << " m\n\n";
  appendKittiTable(out, r.kitti);
  out << "\nRelative pose error, consecutive frames (" << r.rpe.translation_m.count << " pairs)\n";
  if (r.rpe.translation_m.count == 0) {
    out << "  none: a single pose has no frame pair\n";
  } else {
    appendStatsRow(out, "translation", r.rpe.translation_m, "m", 4);
    appendStatsRow(out, "rotation   ", r.rpe.rotation_deg, "deg", 4);
  }
  out << "\nAbsolute trajectory error after rigid alignment, no scale (" << r.ate.position_m.count << " poses)\n";
  appendStatsRow(out, "position   ", r.ate.position_m, "m", 4);
  return out.str();
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          std::array<char, 8> buffer{};
          std::snprintf(buffer.data(), buffer.size(), "\\u%04x", static_cast<unsigned>(c));
          out += buffer.data();
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.17g", value);
  return buffer.data();
}

std::string toJson(const EvaluationReport& r) {
  std::string out = "{\n";
  out += "  \"gt_file\": " + jsonString(r.gt_file) + ",\n";
  out += "  \"est_file\": " + jsonString(r.est_file) + ",\n";
  out += "  \"est_frame\": " + jsonString(r.est_frame) + ",\n";
  out += "  \"pose_count\": " + std::to_string(r.pose_count) + ",\n";
  out += "  \"path_length_m\": " + jsonNumber(r.path_length_m) + ",\n";
  out += "  \"kitti\": " + jsonKitti(r.kitti) + ",\n";
  out += "  \"rpe\": {\"pairs\": " + std::to_string(r.rpe.translation_m.count) +
         ",\n          \"translation_m\": " + jsonStats(r.rpe.translation_m) +
         ",\n          \"rotation_deg\": " + jsonStats(r.rpe.rotation_deg) + "},\n";
  out += "  \"ate\": {\"poses\": " + std::to_string(r.ate.position_m.count) +
         ",\n          \"position_m\": " + jsonStats(r.ate.position_m) + "}\n";
  return out + "}\n";
}

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out << text;
  out.close();
  if (!out) fail(path, "write failed");
}

std::string indent(const std::string& text, const std::string& prefix) {
  std::string out;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += (start == 0 ? "" : prefix) + line + (end == std::string::npos ? "" : "\n");
    start = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

}  // namespace

void writeJson(const std::filesystem::path& path, const EvaluationReport& report) { writeText(path, toJson(report)); }

PooledReport pool(std::vector<EvaluationReport> sequences) {
  PooledReport report;
  std::vector<KittiSegment> all;
  for (const auto& s : sequences) all.insert(all.end(), s.kitti.segments.begin(), s.kitti.segments.end());
  report.pooled = summarizeKitti(std::move(all));
  report.sequences = std::move(sequences);
  return report;
}

std::string formatTable(const PooledReport& report) {
  std::ostringstream out;
  for (const auto& s : report.sequences) out << formatTable(s) << '\n';
  out << "==== pooled over " << report.sequences.size() << " sequences (segment-weighted, as the KITTI benchmark)\n";
  appendKittiTable(out, report.pooled);
  return out.str();
}

std::string toJson(const PooledReport& report) {
  std::string out = "{\n  \"sequences\": [";
  for (std::size_t i = 0; i < report.sequences.size(); ++i) {
    std::string one = toJson(report.sequences[i]);
    if (!one.empty() && one.back() == '\n') one.pop_back();
    out += std::string(i == 0 ? "\n    " : ",\n    ") + indent(one, "    ");
  }
  out += "\n  ],\n  \"pooled\": " + jsonKitti(report.pooled) + "\n}\n";
  return out;
}

void writeJson(const std::filesystem::path& path, const PooledReport& report) { writeText(path, toJson(report)); }

}  // namespace swicp::eval
