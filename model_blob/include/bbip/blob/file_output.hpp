// The host's file output: every file the host tools and the code generator write (blobs,
// datasets, configs, replays, generated sources) goes through write_file_atomically, so the
// final name holds either the file that was there before or the whole new one, never a part.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bbip::blob {

// A write that failed; `path` was left as it was.
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `bytes` into a temporary file beside `path` (".<name>.XXXXXX"), flushes it to the disk
// (fsync), and renames it over `path`; the permissions are a new file's (0666 less the umask).
// On any failure (no space, no permission, a file-size limit, a folder that is not there) the
// temporary file is removed and FileWriteError says which step failed, why (the system's
// words), and that `path` was not changed. A process killed mid-write may leave the temporary
// file behind; never a part of the file under `path`.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace bbip::blob
