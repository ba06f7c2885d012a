#include "swicp/sim/render.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"

namespace swicp::sim {

namespace {

using Colour = std::array<std::uint8_t, 3>;

const std::map<std::uint32_t, Colour>& kittiColours() {
  static const std::map<std::uint32_t, Colour> c = {
      {0, {0, 0, 0}},        {1, {255, 0, 0}},      {10, {100, 150, 245}}, {11, {100, 230, 245}},  {13, {100, 80, 250}},
      {15, {30, 60, 150}},   {18, {80, 30, 180}},   {20, {0, 0, 255}},     {30, {255, 30, 30}},    {40, {255, 0, 255}},
      {44, {255, 150, 255}}, {48, {75, 0, 75}},     {49, {175, 0, 75}},    {50, {255, 200, 0}},    {51, {255, 120, 50}},
      {52, {255, 150, 0}},   {60, {150, 255, 170}}, {70, {0, 175, 0}},     {71, {135, 60, 0}},     {72, {150, 240, 80}},
      {80, {255, 240, 150}}, {81, {255, 0, 0}},     {99, {50, 255, 255}},  {252, {245, 150, 100}}, {253, {255, 0, 100}},
      {254, {255, 30, 30}},  {255, {150, 30, 90}},  {257, {250, 80, 100}}, {258, {180, 30, 80}},   {259, {255, 0, 0}}};
  return c;
}

const std::map<std::uint32_t, Colour>& rellisColours() {
  static const std::map<std::uint32_t, Colour> c = {
      {0, {0, 0, 0}},        {1, {108, 64, 20}},   {3, {0, 102, 0}},      {4, {0, 255, 0}},    {5, {0, 153, 153}},
      {6, {0, 128, 255}},    {7, {0, 0, 255}},     {8, {255, 255, 0}},    {9, {255, 0, 127}},  {10, {64, 64, 64}},
      {12, {255, 0, 0}},     {15, {102, 0, 0}},    {17, {204, 153, 255}}, {18, {102, 0, 204}}, {19, {255, 153, 204}},
      {23, {170, 170, 170}}, {27, {41, 121, 255}}, {31, {134, 255, 239}}, {33, {99, 66, 34}},  {34, {110, 22, 138}}};
  return c;
}

std::string hex(const Colour& c) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

void writePng(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgb, int w, int h) {
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(h) * (1 + 3 * w));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(y) * 3 * w,
               rgb.begin() + static_cast<std::ptrdiff_t>(y + 1) * 3 * w);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 9) != Z_OK)
    fail(path, "PNG compression failed");
  packed.resize(packed_size);
  std::ofstream out(path, std::ios::binary);
  if (!out) fail(path, "cannot open for writing");
  auto be32 = [&](std::uint32_t v) {
    const char b[4] = {static_cast<char>(v >> 24U), static_cast<char>(v >> 16U), static_cast<char>(v >> 8U),
                       static_cast<char>(v)};
    out.write(b, 4);
  };
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    be32(static_cast<std::uint32_t>(data.size()));
    std::vector<std::uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
    be32(static_cast<std::uint32_t>(crc32(0L, body.data(), static_cast<uInt>(body.size()))));
  };
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  out.write(reinterpret_cast<const char*>(signature), 8);
  std::vector<std::uint8_t> ihdr = {static_cast<std::uint8_t>(w >> 24),
                                    static_cast<std::uint8_t>(w >> 16),
                                    static_cast<std::uint8_t>(w >> 8),
                                    static_cast<std::uint8_t>(w),
                                    static_cast<std::uint8_t>(h >> 24),
                                    static_cast<std::uint8_t>(h >> 16),
                                    static_cast<std::uint8_t>(h >> 8),
                                    static_cast<std::uint8_t>(h),
                                    8,
                                    2,
                                    0,
                                    0,
                                    0};
  chunk("IHDR", ihdr);
  chunk("IDAT", packed);
  chunk("IEND", {});
  if (!out) fail(path, "write failed");
}

}  // namespace

Colour classColour(const std::string& ontology, std::uint32_t id) {
  const auto& table = ontology == "rellis3d" ? rellisColours() : kittiColours();
  const auto it = table.find(semanticId(id));
  return it == table.end() ? Colour{128, 128, 128} : it->second;
}

void renderTopDown(const std::filesystem::path& path, const pcl::PointCloud<swicp::ScanPoint>& scan,
                   const RenderOptions& options) {
  const std::string ext = path.extension().string();
  const double scale = options.pixels / (2.0 * options.half_extent);
  // Draw low points first so walls and crowns stay visible over the ground below them.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto& p = scan[i];
    if (p.x == 0.0F && p.y == 0.0F && p.z == 0.0F) continue;
    if (std::fabs(p.x) > options.half_extent || std::fabs(p.y) > options.half_extent) continue;
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scan[a].z < scan[b].z; });
  if (ext == ".png") {
    const int n = options.pixels;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(n) * n * 3, 255);
    for (std::size_t i : order) {
      const auto& p = scan[i];
      // x forward is up in the picture, y left is left.
      const int col = static_cast<int>((options.half_extent - p.y) * scale);
      const int row = static_cast<int>((options.half_extent - p.x) * scale);
      if (col < 0 || row < 0 || col >= n || row >= n) continue;
      const Colour c = classColour(options.ontology, p.label);
      std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<std::ptrdiff_t>(row) * n + col) * 3);
    }
    writePng(path, rgb, n, n);
    return;
  }
  if (ext != ".svg") fail(path, "--render: unsupported picture format '" + ext + "' (use .png or .svg)");
  const std::size_t stride = std::max<std::size_t>(1, order.size() / std::max<std::size_t>(1, options.max_svg_points));
  std::map<std::uint32_t, std::ostringstream> paths;
  for (std::size_t k = 0; k < order.size(); k += stride) {
    const auto& p = scan[order[k]];
    char buf[48];
    std::snprintf(buf, sizeof(buf), "M%.1f %.1fh0", options.half_extent - p.y, options.half_extent - p.x);
    paths[semanticId(p.label)] << buf;
  }
  std::ofstream out(path);
  if (!out) fail(path, "cannot open for writing");
  const double size = 2.0 * options.half_extent;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << size << ' ' << size << "\" width=\""
      << options.pixels << "\" height=\"" << options.pixels
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  for (const auto& [id, d] : paths)
    out << "<path stroke=\"" << hex(classColour(options.ontology, id))
        << "\" stroke-width=\"0.35\" stroke-linecap=\"round\" d=\"" << d.str() << "\"/>\n";
  out << "<circle cx=\"" << options.half_extent << "\" cy=\"" << options.half_extent
      << "\" r=\"0.8\" fill=\"#000\"/>\n</svg>\n";
  if (!out) fail(path, "write failed");
}

}  // namespace swicp::sim
