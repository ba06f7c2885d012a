// swicp_eval: KITTI odometry metric (devkit semantics), per-frame RPE and ATE for one trajectory pair.
// Exit codes: 0 success, 1 bad input (one line naming the file), 2 usage error.
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include <boost/program_options.hpp>

#include "swicp/core/error.hpp"
#include "swicp/eval/report.hpp"
#include "swicp/eval/svg_plot.hpp"
#include "swicp/io/poses.hpp"

namespace po = boost::program_options;

namespace {

struct Arguments {
  std::string gt;
  std::string est;
  std::optional<std::string> calib;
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
  options.add_options()
      ("help,h", "print this help")
      ("gt", po::value<std::string>(), "ground-truth KITTI pose file (camera frame, 12 numbers a line)")
      ("est", po::value<std::string>(), "estimated KITTI pose file, one pose per ground-truth pose")
      ("calib", po::value<std::string>(), "KITTI calib.txt with Tr (needed for --est-frame lidar)")
      ("est-frame", po::value<std::string>()->default_value("camera"),
       "frame of the estimate: camera (as the ground truth) or lidar (converted with Tr * T * Tr^-1)")
      ("json", po::value<std::string>(), "also write the results as JSON to this file")
      ("svg", po::value<std::string>(), "also write a top-view plot (ground truth vs estimate) as SVG");
  return options;
}

std::optional<std::string> optional(const po::variables_map& vm, const char* key) {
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
  args.gt = vm["gt"].as<std::string>();
  args.est = vm["est"].as<std::string>();
  args.calib = optional(vm, "calib");
  args.est_frame = vm["est-frame"].as<std::string>();
  args.json = optional(vm, "json");
  args.svg = optional(vm, "svg");
  if (args.est_frame != "camera" && args.est_frame != "lidar") {
    throw UsageError("--est-frame must be 'camera' or 'lidar', not '" + args.est_frame + "'");
  }
  if (args.est_frame == "lidar" && !args.calib) {
    throw UsageError("--est-frame lidar needs --calib (its Tr maps LiDAR poses to the camera frame)");
  }
  return args;
}

int run(const Arguments& args) {
  const swicp::io::Trajectory gt = swicp::io::readKittiPoses(args.gt);
  swicp::io::Trajectory est = swicp::io::readKittiPoses(args.est);
  if (est.size() != gt.size()) {
    swicp::fail(args.est, "has " + std::to_string(est.size()) + " poses but " + args.gt + " has " +
                              std::to_string(gt.size()) + " (pose counts must match)");
  }
  if (args.est_frame == "lidar") est = swicp::io::lidarToCamera(est, swicp::io::readCalibTr(*args.calib));
  swicp::eval::EvaluationReport report = swicp::eval::evaluate(gt, est);
  report.gt_file = args.gt;
  report.est_file = args.est;
  report.est_frame = args.est_frame;
  std::cout << swicp::eval::formatTable(report);
  if (args.json) swicp::eval::writeJson(*args.json, report);
  if (args.svg) swicp::eval::writeTrajectorySvg(*args.svg, gt, est, {"ground truth vs " + args.est, 800});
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
