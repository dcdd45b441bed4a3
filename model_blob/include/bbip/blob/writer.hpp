// Host-side blob writer. Collects sections, lays them out 16-byte aligned after the section
// table, computes every CRC and returns the bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bbip/blob/verify.hpp"

namespace bbip::blob {

// Host convenience: verifies `bytes` with a workspace sized from the header (no expectations
// on the dimensions). The firmware calls verify() with its own static workspace instead.
Status verify_bytes(const std::vector<std::uint8_t>& bytes, ModelView* out,
                    Diagnostic* diag = nullptr);

// A section tag as its four characters ('?' for an unprintable byte).
std::string tag_text(std::uint32_t tag);
// A verification failure as the host tools print it: "section_crc_mismatch: <message>", and
// " (section ENSM, index 1)" when the diagnostic names a section.
std::string error_text(Status st, const Diagnostic& diag = {});

class Writer {
 public:
  void add_f32(std::uint32_t tag, std::uint32_t index, std::uint32_t rows, std::uint32_t cols,
               const std::vector<float>& values, bool mandatory = true);
  void add_u32(std::uint32_t tag, std::uint32_t index, std::uint32_t rows, std::uint32_t cols,
               const std::vector<std::uint32_t>& values, bool mandatory = true);
  void add_strings(std::uint32_t tag, std::uint32_t index, const std::vector<std::string>& s,
                   bool mandatory = true);
  // Throws std::invalid_argument on a payload that does not fit its shape.
  std::vector<std::uint8_t> finish(const Dims& dims) const;

 private:
  struct Section {
    std::uint32_t tag, index, rows, cols;
    ElementType type;
    bool mandatory;
    std::vector<std::uint8_t> payload;
  };
  std::vector<Section> sections_;
};

}  // namespace bbip::blob
