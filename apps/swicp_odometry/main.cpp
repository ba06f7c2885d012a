// swicp_odometry: semantic-weighted ICP odometry over a sequence folder (see docs/config.md).
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"
#include "swicp/eval/report.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/runner.hpp"
#include "swicp/output/output_folder.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

#include "console_report.hpp"

namespace po = boost::program_options;

namespace {

constexpr int kUsageError = 2;
constexpr int kRunError = 1;

po::options_description mainOptions() {
  po::options_description options("Options");
  options.add_options()("help,h", "print this help, including every config key with its default")(
      "config-markdown", "print the [odometry]/[map]/[registration] key table as Markdown (docs/config.md)")(
      "sequence", po::value<std::string>(), "sequence folder (KITTI, RELLIS-3D or PCD layout)")(
      "config", po::value<std::string>(),
      "INI config (default: configs/<ontology>/default.ini: semantickitti for KITTI layout, rellis3d for RELLIS)")(
      "output", po::value<std::string>(), "output folder (created; existing outputs are overwritten)")(
      "start", po::value<std::size_t>()->default_value(0), "first frame (index into the folder)")(
      "end", po::value<std::size_t>(), "stop before this frame (default: all)")(
      "threads", po::value<unsigned>()->default_value(1),
      "correspondence-search threads, 0 = every hardware thread (results do not depend on it)")(
      "quiet", "no progress line and no metrics table; errors only")("save-map",
                                                                     "write the final local map to OUTPUT/map.pcd")(
      "plugin-dir", po::value<std::vector<std::string>>()->composing(), "extra weight-plugin folder (repeatable)")(
      "verbose", "print which plugin files were loaded")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override any config key, section.key=value (repeatable), e.g. --set stage.class_weight.category.vehicle=0.2");
  return options;
}

po::options_description keyOptions() {
  po::options_description options(
      "Config keys (each also settable as --<section>.<key> VALUE; command line wins over the file)");
  for (const auto& key : swicp::odometry::configKeys()) {
    const std::string doc = key.doc + " [default " + key.default_value + ", " + key.range + "]";
    options.add_options()(key.name().c_str(), po::value<std::string>(), doc.c_str());
  }
  return options;
}

std::vector<std::string> optionNames(const po::options_description& all) {
  std::vector<std::string> names;
  for (const auto& option : all.options()) names.push_back(option->long_name());
  return names;
}

std::string suggestion(const std::string& bad, const po::options_description& all) {
  std::string word = bad;
  while (!word.empty() && word.front() == '-') word.erase(word.begin());
  word = word.substr(0, word.find('='));
  const std::string guess = swicp::closestMatch(word, optionNames(all));
  return guess.empty() ? "" : " (did you mean --" + guess + "?)";
}

std::string required(const po::variables_map& vm, const char* name) {
  if (vm.count(name) == 0) throw po::error(std::string("missing --") + name + " (see --help)");
  return vm[name].as<std::string>();
}

swicp::odometry::RunOptions runOptions(const po::variables_map& vm) {
  swicp::odometry::RunOptions run;
  run.sequence = required(vm, "sequence");
  if (vm.count("config") != 0) run.config = vm["config"].as<std::string>();
  run.start = vm["start"].as<std::size_t>();
  if (vm.count("end") != 0) run.end = vm["end"].as<std::size_t>();
  run.threads = vm["threads"].as<unsigned>();
  if (vm.count("plugin-dir") != 0) {
    for (const auto& dir : vm["plugin-dir"].as<std::vector<std::string>>()) run.plugin_dirs.emplace_back(dir);
  }
  for (const auto& key : swicp::odometry::configKeys()) {
    if (vm.count(key.name()) != 0) run.overrides.push_back(key.name() + "=" + vm[key.name()].as<std::string>());
  }
  if (vm.count("set") != 0) {
    for (const auto& assignment : vm["set"].as<std::vector<std::string>>()) run.overrides.push_back(assignment);
  }
  return run;
}

void printHelp(const po::options_description& all) {
  std::cout << "Usage: swicp_odometry --sequence DIR [--config FILE.ini] --output OUT [--start N] [--end N]\n"
               "                      [--threads N] [--quiet] [--save-map] [--set section.key=value ...]\n\n"
               "Writes OUT/poses.txt (KITTI, ground-truth frame), poses_lidar.txt, poses_tum.txt, frames.csv,\n"
               "optionally map.pcd and, with ground truth, metrics.json and trajectory.svg.\n"
               "Weighting keys ([pipeline], [stage.<name>]) are documented in docs/config.md and set with --set.\n\n"
            << all << '\n';
}

void printMarkdown() {
  std::cout << "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const auto& key : swicp::odometry::configKeys()) std::cout << key.markdownRow() << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description all;
  all.add(mainOptions()).add(keyOptions());
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    std::cerr << "swicp_odometry: unknown option " << e.get_option_name() << suggestion(e.get_option_name(), all)
              << '\n';
    return kUsageError;
  } catch (const po::error& e) {
    std::cerr << "swicp_odometry: " << e.what() << '\n';
    return kUsageError;
  }
  if (vm.count("help") != 0) {
    printHelp(all);
    return 0;
  }
  if (vm.count("config-markdown") != 0) {
    printMarkdown();
    return 0;
  }
  try {
    const swicp::odometry::RunOptions options = runOptions(vm);
    const std::filesystem::path output = required(vm, "output");
    const bool quiet = vm.count("quiet") != 0;
    swicp::WeightPipeline::setVerbose(vm.count("verbose") != 0);
    swicp::app::ConsoleReport console(isatty(STDERR_FILENO) != 0);
    std::vector<swicp::odometry::RunObserver*> also;
    if (!quiet) also.push_back(&console);
    const auto summary = swicp::output::runToFolder(options, output, vm.count("save-map") != 0, also);
    if (!quiet) {
      // runToFolder's metrics name OUT/poses.txt as the estimate, as metrics.json does.
      if (summary.metrics) std::cout << swicp::eval::formatTable(*summary.metrics);
      std::cout << "frames " << summary.frames << ", fallbacks " << summary.fallbacks << ", degenerate "
                << summary.degenerate << ", runtime median " << summary.median_ms << " ms, p95 " << summary.p95_ms
                << " ms; config " << summary.config_file.string() << "; outputs in " << output.string() << '\n';
    }
  } catch (const po::error& e) {
    std::cerr << "swicp_odometry: " << e.what() << '\n';
    return kUsageError;
  } catch (const swicp::Error& e) {
    std::cerr << "swicp_odometry: " << e.what() << '\n';
    return kRunError;
  } catch (const std::exception& e) {
    std::cerr << "swicp_odometry: unexpected error: " << e.what() << '\n';
    return kRunError;
  }
  return 0;
}
