// Small helpers shared by the glTF suites.
#pragma once

#include <cstddef>
#include <cstdlib>  // mkdtemp
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace wavemesh_test {

// A fresh temporary folder (named `prefix`-XXXXXX), removed with everything in it when the
// object goes. path() is empty when the folder could not be made.
class TempDir {
 public:
  explicit TempDir(const char* prefix = "wavemesh-gltf") {
    std::string pattern = (std::filesystem::temp_directory_path() / (std::string(prefix) + "-XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    path_ = ::mkdtemp(name.data()) ? std::string(name.data()) : std::string();
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // How many entries the folder holds now.
  size_t entries() const {
    size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(path_)) n += e.exists();
    return n;
  }

 private:
  std::string path_;
};

}  // namespace wavemesh_test
