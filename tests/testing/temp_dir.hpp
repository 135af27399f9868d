#pragma once

// A scratch folder per test and the message an expected exception carries.

#include <exception>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace rgbdlab::test {

/// A scratch folder under the system temp dir named after the running test, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "rgbdlab_test") {
    const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(unit.random_seed()) + "_" +
             unit.current_test_info()->test_suite_name() + "_" + unit.current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

/// An empty folder `suite`/`name` under the system temp dir, kept after the test for inspection.
inline std::filesystem::path FreshTempDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / suite / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The message of the exception that `f` throws, or "" if it throws none.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace rgbdlab::test
