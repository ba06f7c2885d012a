#include "temp_input.hpp"

#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

namespace swicp::fuzz {

namespace {

// Removes the private folder at exit so repeated runs leave nothing behind.
class PrivateFolder {
 public:
  PrivateFolder() {
    std::error_code ec;
    const std::filesystem::path shm = "/dev/shm";
    const auto base = std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
    path_ = base / ("swicp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~PrivateFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

std::filesystem::path writeTempInput(Bytes input, std::string_view file_name) {
  static const PrivateFolder folder;
  const auto path = folder.path() / std::string(file_name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(input.data()), static_cast<std::streamsize>(input.size()));
  out.close();
  require(static_cast<bool>(out), "harness could not write " + path.string());
  return path;
}

}  // namespace swicp::fuzz
