// swicp_eval: KITTI odometry metric (devkit semantics), per-frame RPE and ATE for one trajectory pair,
// or for several pairs with the KITTI numbers pooled over all their segments.
// Exit codes: 0 success, 1 bad input (one line naming the file), 2 usage error.
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "swicp/core/error.hpp"
#include "swicp/eval/report.hpp"
#include "swicp/eval/svg_plot.hpp"
#include "swicp/io/poses.hpp"

namespace po = boost::program_options;

namespace {

struct Arguments {
  std::vector<std::string> gt;  // one or more sequences, paired with est in order
  std::vector<std::string> est;
  std::vector<std::string> calib;  // none, one for all, or one per sequence
  std::string est_frame = "camera";
  std::optional<std::string> json;
  std::optional<std::string> svg;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

po::options_description describeOptions() {
  po::options_description options("swicp_eval --gt GT.txt --est EST.txt [options]");
  options.add_options()("help,h", "print this help")(
      "gt", po::value<std::vector<std::string>>()->composing(),
      "ground-truth KITTI pose file (camera frame, 12 numbers a line); repeat with --est to pool sequences")(
      "est", po::value<std::vector<std::string>>()->composing(),
      "estimated KITTI pose file, one pose per ground-truth pose")(
      "calib", po::value<std::vector<std::string>>()->composing(),
      "KITTI calib.txt with Tr (needed for --est-frame lidar): once, or once per sequence")(
      "est-frame", po::value<std::string>()->default_value("camera"),
      "frame of the estimate: camera (as the ground truth) or lidar (converted with Tr * T * Tr^-1)")(
      "json", po::value<std::string>(), "also write the results as JSON to this file")(
      "svg", po::value<std::string>(), "also write a top-view plot (ground truth vs estimate) as SVG (one sequence)");
  return options;
}

std::optional<std::string> optionalValue(const po::variables_map& vm, const char* key) {
  if (vm.count(key) == 0) return std::nullopt;
  return vm[key].as<std::string>();
}

/// Parses the command line; returns nothing when --help was printed.
std::optional<Arguments> parseArguments(int argc, char** argv) {
  const po::options_description options = describeOptions();
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  if (vm.count("help") != 0) {
    std::cout << options << '\n';
    return std::nullopt;
  }
  if (vm.count("gt") == 0 || vm.count("est") == 0) throw UsageError("--gt and --est are required (see --help)");
  Arguments args;
  args.gt = vm["gt"].as<std::vector<std::string>>();
  args.est = vm["est"].as<std::vector<std::string>>();
  if (vm.count("calib") != 0) args.calib = vm["calib"].as<std::vector<std::string>>();
  if (args.gt.size() != args.est.size()) {
    throw UsageError("give one --est per --gt (" + std::to_string(args.gt.size()) + " --gt, " +
                     std::to_string(args.est.size()) + " --est)");
  }
  if (args.calib.size() > 1 && args.calib.size() != args.gt.size()) {
    throw UsageError("give --calib once or once per sequence (" + std::to_string(args.calib.size()) + " for " +
                     std::to_string(args.gt.size()) + " sequences)");
  }
  args.est_frame = vm["est-frame"].as<std::string>();
  args.json = optionalValue(vm, "json");
  args.svg = optionalValue(vm, "svg");
  if (args.est_frame != "camera" && args.est_frame != "lidar") {
    throw UsageError("--est-frame must be 'camera' or 'lidar', not '" + args.est_frame + "'");
  }
  if (args.svg && args.gt.size() > 1) throw UsageError("--svg plots one sequence; give a single --gt/--est pair");
  if (args.est_frame == "lidar" && args.calib.empty()) {
    throw UsageError("--est-frame lidar needs --calib (its Tr maps LiDAR poses to the camera frame)");
  }
  return args;
}

swicp::eval::EvaluationReport evaluateOne(const Arguments& args, std::size_t i, swicp::io::Trajectory* gt_out,
                                          swicp::io::Trajectory* est_out) {
  const swicp::io::Trajectory gt = swicp::io::readKittiPoses(args.gt[i]);
  swicp::io::Trajectory est = swicp::io::readKittiPoses(args.est[i]);
  if (est.size() != gt.size()) {
    swicp::fail(args.est[i], "has " + std::to_string(est.size()) + " poses but " + args.gt[i] + " has " +
                                 std::to_string(gt.size()) + " (pose counts must match)");
  }
  if (args.est_frame == "lidar") {
    const std::string& calib = args.calib.size() == 1 ? args.calib.front() : args.calib.at(i);
    est = swicp::io::lidarToCamera(est, swicp::io::readCalibTr(calib));
  }
  swicp::eval::EvaluationReport report = swicp::eval::evaluate(gt, est);
  report.gt_file = args.gt[i];
  report.est_file = args.est[i];
  report.est_frame = args.est_frame;
  if (gt_out != nullptr) *gt_out = gt;
  if (est_out != nullptr) *est_out = est;
  return report;
}

int run(const Arguments& args) {
  if (args.gt.size() == 1) {
    swicp::io::Trajectory gt;
    swicp::io::Trajectory est;
    const swicp::eval::EvaluationReport report = evaluateOne(args, 0, &gt, &est);
    std::cout << swicp::eval::formatTable(report);
    if (args.json) swicp::eval::writeJson(*args.json, report);
    if (args.svg) swicp::eval::writeTrajectorySvg(*args.svg, gt, est, {"ground truth vs " + args.est[0], 800});
    return 0;
  }
  std::vector<swicp::eval::EvaluationReport> reports;
  for (std::size_t i = 0; i < args.gt.size(); ++i) reports.push_back(evaluateOne(args, i, nullptr, nullptr));
  const swicp::eval::PooledReport pooled = swicp::eval::pool(std::move(reports));
  std::cout << swicp::eval::formatTable(pooled);
  if (args.json) swicp::eval::writeJson(*args.json, pooled);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = parseArguments(argc, argv);
    return args ? run(*args) : 0;
  } catch (const UsageError& e) {
    std::cerr << "swicp_eval: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swicp_eval: " << e.what() << '\n';
    return 1;
  }
}
