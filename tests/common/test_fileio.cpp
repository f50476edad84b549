// common/fileio.h: atomic writes. The hostile-use mechanisms of the same file (signals during a
// write, bounded reads, output-path checks) are tested with the hostile-use table in
// tests/hostile/test_reliability.cpp.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "strider/common/fileio.h"

using namespace strider;
namespace fs = std::filesystem;

TEST_CASE("write_file_atomic writes through to a device instead of replacing it", "[fileio]") {
  write_file_atomic("/dev/null", "discarded");
  CHECK(fs::is_character_file("/dev/null"));
}

TEST_CASE("write_file_atomic replaces a file whole and leaves no temporary beside it", "[fileio]") {
  const fs::path dir = fs::temp_directory_path() / "strider-common-fileio-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string target = (dir / "out.txt").string();
  std::ofstream(target) << "an older and longer content";
  write_file_atomic(target, "new");
  CHECK(read_text_file(target) == "new");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  CHECK(names == std::vector<std::string>{"out.txt"});
  fs::remove_all(dir);
}
