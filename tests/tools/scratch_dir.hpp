// A scratch directory for one test: <temp>/bbip_<name>_<pid>, emptied when made and removed
// when it goes out of scope, so repeated test runs do not fill the disk. When the test that made
// it has failed, it is kept and its path printed, so its files can be read.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

namespace bbip::test {

class ScratchDir {
 public:
  // kRemove for directories that outlive a test (function-local statics shared by the tests of
  // a file): they are removed at exit, when no test is running to ask about.
  enum class OnFailure { kKeep, kRemove };

  explicit ScratchDir(const std::string& name, OnFailure on_failure = OnFailure::kKeep)
      : path_(std::filesystem::temp_directory_path() /
              ("bbip_" + name + "_" + std::to_string(::getpid()))),
        on_failure_(on_failure) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (on_failure_ == OnFailure::kKeep && ::testing::Test::HasFailure()) {
      std::fprintf(stderr, "test failed; its files are kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;  // a destructor must not throw; a leftover is only a leftover
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir(ScratchDir&&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // Implicit on purpose: a ScratchDir goes wherever the code under test takes a path.
  operator const std::filesystem::path&() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& rel) const { return path_ / rel; }

 private:
  std::filesystem::path path_;
  OnFailure on_failure_;
};

}  // namespace bbip::test
