// swicp_simulate: writes a synthetic labelled LiDAR sequence (see docs/simulator.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <vector>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/sim/simulator.hpp"

namespace po = boost::program_options;

namespace {

void writeClassStats(const std::string& path, const swicp::sim::SimSummary& summary, const std::string& scenario) {
  const swicp::LabelMap labels = swicp::LabelMap::builtin(scenario == "offroad" ? "rellis3d" : "semantickitti");
  std::ofstream out(path);
  if (!out) swicp::fail(path, "--class-stats: cannot open for writing");
  out << "id,name,points,percent\n";
  std::vector<std::pair<std::uint64_t, std::uint32_t>> rows;
  std::uint64_t total = 0;
  for (const auto& [id, n] : summary.gt_counts) {
    rows.emplace_back(n, id);
    total += n;
  }
  // No-returns of organised sensors are "void" points in the files, as in RELLIS-3D.
  const std::uint64_t voids = summary.points - summary.labelled;
  if (voids > 0) {
    auto it = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.second == 0; });
    if (it == rows.end())
      rows.emplace_back(voids, 0);
    else
      it->first += voids;
    total += voids;
  }
  std::sort(rows.rbegin(), rows.rend());
  for (const auto& [n, id] : rows) {
    const swicp::ClassInfo* info = labels.byId(id);
    out << id << ',' << (info != nullptr ? info->name : "?") << ',' << n << ','
        << 100.0 * static_cast<double>(n) / static_cast<double>(total) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description desc(
      "swicp_simulate --scenario urban|urban-dynamic|highway|offroad --frames N --seed S --out DIR [options]");
  long frames = 0;
  unsigned long long seed = 1;
  std::string labels = "predicted";
  swicp::sim::SimOptions opt;
  std::string out;
  std::string trajectory;
  std::string render;
  std::string confusion;
  long render_frame = 0;
  std::string class_stats;
  std::string platform = "car";
  bool no_point_times = false;
  desc.add_options()("help,h", "this help")                                                            //
      ("scenario", po::value(&opt.scenario)->required(), "urban | urban-dynamic | highway | offroad")  //
      ("frames", po::value(&frames)->required(), "number of scans (at --rate)")                        //
      ("seed", po::value(&seed)->default_value(1), "random seed (same seed, same bytes)")              //
      ("out", po::value(&out)->required(), "output sequence folder")                                   //
      ("platform", po::value(&platform)->default_value("car"),
       "car | handheld | legged: what carries the sensor (handheld: a person walking 0.8-1.6 m/s with stops and "
       "look-around turns, sensor at 1.2-1.8 m; legged: a robot at 0.5-1.5 m/s, sensor at 0.5-0.7 m)")  //
      ("rate", po::value(&opt.rate)->default_value(10.0),
       "frames per second, (0, 100]; each frame is one 0.1 s sweep starting at k/rate (2 = every 5th sweep)")        //
      ("sensor", po::value(&opt.sensor), "hdl64 | os1-64 | vlp32 (default: hdl64, offroad os1-64)")                  //
      ("labels", po::value(&labels)->default_value("predicted"), "gt | predicted")                                   //
      ("confusion", po::value(&confusion), "confusion-model config (default configs/sim/confusion_<ontology>.ini)")  //
      ("skew", po::bool_switch(&opt.skew), "motion skew during the sweep; writes point_times/")                      //
      ("no-point-times", po::bool_switch(&no_point_times),
       "with --skew: write no point_times/, like RELLIS-3D's and KITTI's scan files (distorted, not deskewable)")  //
      ("ideal-sensor", po::bool_switch(&opt.ideal_sensor),
       "perfectly calibrated sensor without mixed pixels (default: the model's calibration error)")     //
      ("trajectory", po::value(&trajectory), "follow these KITTI camera-frame poses (first --frames)")  //
      ("render", po::value(&render), "top-down picture of one scan (.png or .svg)")                     //
      ("render-frame", po::value(&render_frame)->default_value(0), "which scan --render shows")         //
      ("class-stats", po::value(&class_stats),
       "write ground-truth per-class point fractions (CSV: id,name,points,percent)");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help") != 0U) {
      std::cout << desc << '\n';
      return 0;
    }
    po::notify(vm);
    if (frames <= 0) throw swicp::Error("--frames: must be at least 1 (got " + std::to_string(frames) + ")");
    if (labels != "gt" && labels != "predicted")
      throw swicp::Error("--labels: must be 'gt' or 'predicted' (got '" + labels + "')");
    if (render_frame < 0) throw swicp::Error("--render-frame: must not be negative");
    if (no_point_times && !opt.skew) throw swicp::Error("--no-point-times: only meaningful with --skew");
    opt.point_times = !no_point_times;
    opt.platform = swicp::sim::parsePlatform(platform);
    if (!(opt.rate > 0.0 && opt.rate <= 100.0))
      throw swicp::Error("--rate: must be in (0, 100] Hz (got " + std::to_string(opt.rate) + ")");
    opt.frames = static_cast<std::size_t>(frames);
    opt.seed = seed;
    opt.predicted_labels = labels == "predicted";
    opt.trajectory = trajectory;
    opt.render = render;
    opt.render_frame = static_cast<std::size_t>(render_frame);
    opt.confusion = confusion;
    const auto start = std::chrono::steady_clock::now();
    const auto summary = swicp::sim::simulateSequence(opt, out);
    if (!class_stats.empty()) writeClassStats(class_stats, summary, opt.scenario);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "%s: %zu frames, %.1f m, %.0f points/scan, %.1f %% labels wrong, %.1f s (%.1f scans/s)\n", out.c_str(),
        summary.frames, summary.path_length, static_cast<double>(summary.points) / static_cast<double>(summary.frames),
        summary.labelled > 0 ? 100.0 * static_cast<double>(summary.mislabelled) / static_cast<double>(summary.labelled)
                             : 0.0,
        seconds, static_cast<double>(summary.frames) / seconds);
    return 0;
  } catch (const po::error& e) {
    std::cerr << "swicp_simulate: " << e.what() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "swicp_simulate: " << e.what() << '\n';
  }
  return 1;
}
