// A scratch folder for one test, shared by the test folders (tests/CMakeLists.txt puts tests/ on
// every test's include path): unique per process and test, empty when created, removed with it
// (and so are the per-process and per-test folders above it once they are empty, so a ctest run
// leaves nothing in the temp folder).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace pointing::testing {

class ScratchDir {
 public:
  /// <temp>/pointing_<pid>/<Suite>.<Test>[/<name>], emptied first.
  explicit ScratchDir(const std::string& name = "") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() / ("pointing_" + std::to_string(::getpid()));
    path_ = root_ / (info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test");
    if (!name.empty()) path_ /= name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
    // Parents up to root_ (a parameterised suite's name holds a '/'); remove() fails, and the
    // walk stops, at the first that still holds another ScratchDir's folder.
    for (auto p = path_.parent_path(); p.string().size() >= root_.string().size();
         p = p.parent_path()) {
      if (!std::filesystem::remove(p, ignored)) break;
    }
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  /// Writes `text` (bytes as given) to `name` in the folder and returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  std::filesystem::path root_;  // <temp>/pointing_<pid>
  std::filesystem::path path_;
};

}  // namespace pointing::testing
