// bbip codegen: a verified model blob -> model_dims.hpp (dimensions, names and DoF index tables
// as constexpr, layout static_asserts) and model_data.cpp (the blob as an aligned const array for
// flash). See codegen/README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bbip::codegen {

struct Generated {
  std::string dims_header;  // model_dims.hpp
  std::string data_source;  // model_data.cpp
};

// Throws std::runtime_error if the blob does not verify or `name` is not a C++ identifier.
Generated generate(const std::vector<std::uint8_t>& blob, const std::string& name,
                   const std::string& source_label);

void write(const Generated& g, const std::filesystem::path& out_dir);

}  // namespace bbip::codegen
