#include "swicp/io/sequence.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <system_error>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"

namespace swicp::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kRellisScanDir = "os1_cloud_node_kitti_bin";
constexpr const char* kRellisLabelDir = "os1_cloud_node_semantickitti_label_id";

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool hasFilesWithExtension(const fs::path& dir, const std::string& extension) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && lower(entry.path().extension().string()) == extension) return true;
  }
  return false;
}

/// The trailing digits of a file stem ("000104" -> 104, "scan_12" -> 12); throws when there are none.
std::uint64_t frameNumberOf(const fs::path& file) {
  const std::string stem = file.stem().string();
  std::size_t start = stem.size();
  while (start > 0 && std::isdigit(static_cast<unsigned char>(stem[start - 1])) != 0) --start;
  if (start == stem.size() || stem.size() - start > 18) {
    fail(file, "cannot read a frame number from the file name (expected trailing digits, e.g. 000042)");
  }
  return std::stoull(stem.substr(start));
}

std::string frameLabel(std::uint64_t number) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%06llu", static_cast<unsigned long long>(number));
  return buffer.data();
}

bool pathMentionsRellis(const fs::path& dir) {
  for (const auto& part : fs::absolute(dir)) {
    if (lower(part.string()).find("rellis") != std::string::npos) return true;
  }
  return false;
}

/// A per-frame sidecar folder: every frame must have its file once the folder exists.
fs::path sidecarFile(const fs::path& folder, const fs::path& scan, const std::string& extension) {
  fs::path file = folder / (scan.stem().string() + extension);
  if (!isFile(file)) fail(file, "missing: " + folder.filename().string() + "/ exists, so every scan needs its file");
  return file;
}

}  // namespace

std::string layoutName(Layout layout) {
  switch (layout) {
    case Layout::kitti:
      return "kitti";
    case Layout::rellis:
      return "rellis";
    case Layout::pcd:
      return "pcd";
  }
  return "unknown";
}

Sequence Sequence::open(const fs::path& dir, const SequenceOptions& options) {
  if (!isDir(dir)) fail(dir, "sequence folder does not exist");
  Sequence seq;
  seq.dir_ = dir;
  if (isDir(dir / kRellisScanDir)) {
    seq.layout_ = Layout::rellis;
    seq.ontology_ = "rellis3d";
    seq.findFrames(dir / kRellisScanDir, ".bin");
    seq.attachSidecars(dir / kRellisLabelDir);
  } else if (isDir(dir / "velodyne")) {
    seq.layout_ = Layout::kitti;
    // RELLIS-3D frames are often re-packed in SemanticKITTI folders (velodyne/, labels/); the folder
    // name is then the only hint, and [dataset] ontology overrides it.
    seq.ontology_ = pathMentionsRellis(dir) ? "rellis3d" : "semantickitti";
    seq.findFrames(dir / "velodyne", ".bin");
    seq.attachSidecars(dir / "labels");
  } else if (hasFilesWithExtension(dir, ".pcd")) {
    seq.layout_ = Layout::pcd;
    seq.ontology_ = pathMentionsRellis(dir) ? "rellis3d" : "semantickitti";
    seq.findFrames(dir, ".pcd");
  } else {
    fail(dir, "not a sequence folder: expected velodyne/, os1_cloud_node_kitti_bin/ or *.pcd files");
  }
  if (options.ontology) {
    if (*options.ontology != "semantickitti" && *options.ontology != "rellis3d") {
      throw Error("unknown ontology '" + *options.ontology + "' (known: semantickitti, rellis3d)");
    }
    seq.ontology_ = *options.ontology;
  }
  seq.loadTextFiles();
  return seq;
}

void Sequence::findFrames(const fs::path& scan_dir, const std::string& extension) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(scan_dir, ec)) {
    if (!entry.is_regular_file() || lower(entry.path().extension().string()) != extension) continue;
    frames_.push_back({frameNumberOf(entry.path()), entry.path(), {}, {}, {}});
  }
  if (ec) fail(scan_dir, "cannot list folder: " + ec.message());
  if (frames_.empty()) fail(scan_dir, "no *" + extension + " scans in folder");
  std::sort(frames_.begin(), frames_.end(), [](const Frame& a, const Frame& b) { return a.number < b.number; });
  for (std::size_t i = 1; i < frames_.size(); ++i) {
    if (frames_[i].number == frames_[i - 1].number) {
      fail(frames_[i].scan, "duplicate frame number " + std::to_string(frames_[i].number) + " (also " +
                                frames_[i - 1].scan.filename().string() + ")");
    }
    if (frames_[i].number != frames_[i - 1].number + 1) {
      fail(scan_dir, "frame " + frameLabel(frames_[i - 1].number + 1) + " is missing (between " +
                         frames_[i - 1].scan.filename().string() + " and " + frames_[i].scan.filename().string() +
                         "); frames must be consecutive");
    }
  }
}

void Sequence::attachSidecars(const fs::path& label_dir) {
  has_labels_ = isDir(label_dir);
  has_probabilities_ = isDir(dir_ / "probs");
  has_point_times_ = isDir(dir_ / "point_times");
  for (Frame& frame : frames_) {
    if (has_labels_) frame.labels = sidecarFile(label_dir, frame.scan, ".label");
    if (has_probabilities_) frame.probabilities = sidecarFile(dir_ / "probs", frame.scan, ".bin");
    if (has_point_times_) frame.point_times = sidecarFile(dir_ / "point_times", frame.scan, ".bin");
  }
}

namespace {

/// A per-sequence list (poses, times) matched to the frames: either one entry per frame, or a full
/// list from frame 0 in which the frames' numbers index the entries (a sub-range of a long sequence).
template <typename List>
List selectFrames(const List& all, const std::vector<std::uint64_t>& numbers, const fs::path& file) {
  if (all.size() == numbers.size()) return all;
  if (!numbers.empty() && numbers.back() < all.size()) {
    List picked;
    for (const auto n : numbers) picked.push_back(all[n]);
    return picked;
  }
  fail(file, "has " + std::to_string(all.size()) + " entries but the folder has " + std::to_string(numbers.size()) +
                 " scans (frames " + std::to_string(numbers.front()) + ".." + std::to_string(numbers.back()) + ")");
}

}  // namespace

void Sequence::loadTextFiles() {
  std::vector<std::uint64_t> numbers;
  for (const auto& frame : frames_) numbers.push_back(frame.number);
  if (isFile(dir_ / "calib.txt")) {
    try {
      calib_tr_ = readCalibTr(dir_ / "calib.txt");
    } catch (const Error&) {
      // RELLIS-3D's calib.txt describes the camera only; its poses are used as given.
      if (layout_ != Layout::rellis) throw;
    }
  }
  if (isFile(dir_ / "poses.txt"))
    ground_truth_ = selectFrames(readKittiPoses(dir_ / "poses.txt"), numbers, dir_ / "poses.txt");
  if (isFile(dir_ / "times.txt")) times_ = selectFrames(readTimes(dir_ / "times.txt"), numbers, dir_ / "times.txt");
}

std::string Sequence::frameName(std::size_t i) const { return frames_.at(i).scan.stem().string(); }

std::uint64_t Sequence::frameNumber(std::size_t i) const { return frames_.at(i).number; }

const fs::path& Sequence::scanPath(std::size_t i) const { return frames_.at(i).scan; }

Scan Sequence::readScan(std::size_t i, ReadStats* stats) const {
  const Frame& frame = frames_.at(i);
  if (layout_ == Layout::pcd) return readPcdScan(frame.scan, stats);
  Scan scan = readKittiBinAllRecords(frame.scan);
  const std::size_t n = scan.size();
  if (!frame.labels.empty()) {
    const auto labels = readLabels(frame.labels, n);
    for (std::size_t k = 0; k < n; ++k) scan[k].label = semanticId(labels[k]);
  }
  if (!frame.probabilities.empty()) {
    const auto probabilities = readProbabilities(frame.probabilities, n);
    for (std::size_t k = 0; k < n; ++k) scan[k].probability = probabilities[k];
  }
  if (!frame.point_times.empty()) {
    const auto times = readPointTimes(frame.point_times, n);
    for (std::size_t k = 0; k < n; ++k) scan[k].time = times[k];
  }
  ReadStats local;
  local.points_in_file = n;
  dropNonFinite(scan, &local);
  if (scan.empty()) fail(frame.scan, "all " + std::to_string(n) + " points have non-finite coordinates");
  if (stats != nullptr) *stats = local;
  return scan;
}

}  // namespace swicp::io
