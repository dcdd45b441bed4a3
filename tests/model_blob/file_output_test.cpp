// The host's file output (bbip/blob/file_output.hpp, issue 25): a write that fails, for lack of
// space, of a folder that takes files, or because the writer was killed, never leaves a part of
// the file under its name; the file that was there stays, and the error says why.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "bbip/blob/file_output.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"

namespace {

namespace fs = std::filesystem;
using bbip::blob::FileWriteError;
using bbip::blob::write_file_atomically;

// A fresh folder under the system's temporary folder.
fs::path fresh_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("bbip_file_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_in(const fs::path& d) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(d))
    v.push_back(e.path().filename().string());
  return v;
}

TEST(FileOutput, WritesTheWholeFileWithANewFilesModeAndNoTemporaryLeft) {
  const fs::path d = fresh_dir("whole");
  const std::string text(100000, 'a');
  write_file_atomically(d / "model.blob", text);
  EXPECT_EQ(read(d / "model.blob"), text);
  EXPECT_EQ(names_in(d), std::vector<std::string>{"model.blob"});
  const mode_t mask = ::umask(0);
  (void)::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat((d / "model.blob").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777u, 0666u & ~mask);
  write_file_atomically(d / "model.blob", "new");
  EXPECT_EQ(read(d / "model.blob"), "new");
  fs::remove_all(d);
}

// A full disk, as the kernel reports it to a process over its file-size limit: the write fails
// part way, and the file under the name is the old one.
TEST(FileOutput, AWriteThatRunsOutOfSpaceKeepsTheOldFile) {
  const fs::path d = fresh_dir("full");
  write_file_atomically(d / "demo.csv", "old");
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);  // the write returns EFBIG instead
  struct rlimit limit = old_limit;
  limit.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string what;
  try {
    write_file_atomically(d / "demo.csv", std::string(1 << 20, 'x'));
  } catch (const FileWriteError& e) {
    what = e.what();
  }
  // The same through the dataset writer.
  std::string csv_what;
  Eigen::MatrixXd values = Eigen::MatrixXd::Ones(20000, 4);
  try {
    bbip::host::write_csv(d / "demo.csv", {"t", "a", "b", "c"}, values, 6);
  } catch (const FileWriteError& e) {
    csv_what = e.what();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old_limit), 0);
  (void)::signal(SIGXFSZ, old_handler);
  EXPECT_NE(what.find("write failed after 4096 of 1048576 bytes"), std::string::npos) << what;
  EXPECT_NE(what.find("the file was not changed"), std::string::npos) << what;
  EXPECT_NE(csv_what.find("write failed"), std::string::npos) << csv_what;
  EXPECT_EQ(read(d / "demo.csv"), "old");
  EXPECT_EQ(names_in(d), std::vector<std::string>{"demo.csv"});
  fs::remove_all(d);
}

// A folder that takes no new files: /proc refuses them even to root; a folder without write
// permission refuses them to anyone else.
TEST(FileOutput, AFolderThatTakesNoFilesIsTheError) {
  std::string what;
  try {
    bbip::host::write_file_bytes("/proc/self/model.blob", {1, 2, 3});
  } catch (const FileWriteError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("/proc/self/model.blob: cannot create a temporary file in /proc/self"),
            std::string::npos)
      << what;
  EXPECT_FALSE(fs::exists("/proc/self/model.blob"));
  EXPECT_THROW(write_file_atomically("/nonexistent_bbip_folder/model.blob", "x"), FileWriteError);
  if (::geteuid() != 0) {
    const fs::path d = fresh_dir("read_only");
    write_file_atomically(d / "model.blob", "old");
    fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(write_file_atomically(d / "model.blob", "new"), FileWriteError);
    fs::permissions(d, fs::perms::owner_all);
    EXPECT_EQ(read(d / "model.blob"), "old");
    fs::remove_all(d);
  }
}

// A writer killed at any moment: the name holds the old file or the whole new one. The kill
// lands at different points of a 32 MB write (the temporary file it may leave is not the name).
TEST(FileOutput, AWriterKilledMidWayNeverLeavesAPartOfTheFile) {
  const fs::path d = fresh_dir("killed");
  const std::string big(32 << 20, 'n');
  int old_seen = 0, new_seen = 0;
  // -1: not killed, the write finishes.
  for (const int delay_us : {0, 200, 1000, 3000, 10000, 30000, 100000, -1}) {
    write_file_atomically(d / "model.blob", "old");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        write_file_atomically(d / "model.blob", big);
      } catch (...) {
        ::_exit(2);
      }
      ::_exit(0);
    }
    if (delay_us >= 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      (void)::kill(child, SIGKILL);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    if (delay_us < 0) {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    const std::string now = read(d / "model.blob");
    EXPECT_TRUE(now == "old" || now == big)
        << "after " << delay_us << " us: " << now.size() << " bytes";
    old_seen += now == "old" ? 1 : 0;
    new_seen += now == big ? 1 : 0;
  }
  std::printf("8 writers, 7 killed: the old file %d times, the whole new one %d times\n", old_seen,
              new_seen);
  EXPECT_GE(new_seen, 1);  // the one not killed
  fs::remove_all(d);
}

}  // namespace
