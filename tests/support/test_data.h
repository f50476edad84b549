#pragma once
// Where the data-driven tests find the shared BVH data: $STRIDER_DATA, else the configured path.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace strider::test {

inline std::filesystem::path data_dir() {
  const char* env = std::getenv("STRIDER_DATA");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(STRIDER_DEFAULT_DATA);
}

// Every .bvh file under the data directory, sorted.
inline std::vector<std::filesystem::path> all_bvh_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(data_dir()))
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

inline std::filesystem::path golden(const std::string& name) {
  return data_dir() / "golden" / name;
}

}  // namespace strider::test
