#include "bbip/blob/file_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace bbip::blob {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& step, int err) {
  throw FileWriteError(path.string() + ": " + step + ": " + std::strerror(err) +
                       " (the file was not changed)");
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string tmp = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(path, "cannot create a temporary file in " + dir.string(), errno);
  const auto abandon = [&](const std::string& step, int err, bool open) {
    if (open) (void)::close(fd);
    (void)::unlink(tmp.c_str());
    fail(path, step, err);
  };
  const mode_t mask = ::umask(0);
  (void)::umask(mask);
  if (::fchmod(fd, static_cast<mode_t>(0666 & ~mask)) != 0)
    abandon("cannot set its mode", errno, true);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      abandon("write failed after " + std::to_string(done) + " of " + std::to_string(bytes.size()) +
                  " bytes",
              n < 0 ? errno : ENOSPC, true);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("cannot flush it to the disk", errno, true);
  if (::close(fd) != 0) abandon("cannot close it", errno, false);
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    abandon("cannot rename it into place", errno, false);
}

}  // namespace bbip::blob
