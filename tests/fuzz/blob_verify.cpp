// libFuzzer target: the model blob verifier (model_blob/, firmware side) on any bytes.
// The first byte picks the mode: even, the rest is verified as it is (the checks before and at
// each CRC); odd, the rest's CRCs are first recomputed where the header and the section table
// say they are (reseal()), so the fuzzer also reaches the checks behind the CRCs: bounds,
// alignment, overlap, shapes, values. Any status is an answer; a crash, a leak or undefined
// behaviour is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"

namespace {

namespace blob = bbip::blob;

std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v = 0;
  if (at + 4 <= b.size()) std::memcpy(&v, b.data() + at, 4);
  return v;
}
void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  if (at + 4 <= b.size()) std::memcpy(b.data() + at, &v, 4);
}

// The CRCs of the payloads, the section table and the header, in that order, where they lie
// inside the bytes (the verifier still checks every field; this only makes them agree).
void reseal(std::vector<std::uint8_t>& b) {
  if (b.size() < 64) return;
  const std::uint32_t count = u32(b, blob::hdr::kSectionCount);
  const std::uint32_t table = u32(b, blob::hdr::kTableOffset);
  const std::size_t entry = 32;
  if (count <= 64 && table <= b.size() && count * entry <= b.size() - table) {
    for (std::uint32_t s = 0; s < count; ++s) {
      const std::size_t e = table + s * entry;
      const std::uint32_t off = u32(b, e + blob::sec::kOffset);
      const std::uint32_t size = u32(b, e + blob::sec::kSize);
      if (off <= b.size() && size <= b.size() - off)
        put_u32(b, e + blob::sec::kCrc, blob::crc32(b.data() + off, size));
    }
    put_u32(b, blob::hdr::kTableCrc, blob::crc32(b.data() + table, count * entry));
  }
  put_u32(b, blob::hdr::kHeaderCrc, blob::crc32(b.data(), blob::hdr::kHeaderCrc));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // A heap copy of exactly the blob's bytes: ASan sees a read past its end.
  std::vector<std::uint8_t> b(data + 1, data + size);
  if ((data[0] & 1u) != 0) reseal(b);
  blob::Dims dims{};
  std::size_t floats = 1;
  if (blob::peek_dims(b.data(), b.size(), &dims) == blob::Status::kOk && dims.observed <= 1024)
    floats = blob::verify_workspace_floats(dims.observed);
  std::vector<float> workspace(floats);
  blob::ModelView view;
  blob::Diagnostic diag;
  const blob::Status s =
      blob::verify(b.data(), b.size(), nullptr, workspace.data(), workspace.size(), &view, &diag);
  if (blob::status_name(s) == nullptr || blob::status_message(s) == nullptr) __builtin_trap();
  return 0;
}
