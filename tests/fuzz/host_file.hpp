// The fuzz input as a file for the host readers that take a path (one file per fuzzer process,
// rewritten for each input).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

inline const std::filesystem::path& fuzz_input_file(const std::uint8_t* data, std::size_t size,
                                                    const char* suffix) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("bbip_fuzz_" + std::to_string(getpid()) + suffix);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  if (std::fclose(f) != 0) __builtin_trap();
  return path;
}
