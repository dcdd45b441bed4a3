#include "bbip/blob/writer.hpp"

#include <cstring>
#include <stdexcept>

namespace bbip::blob {
namespace {

template <typename T>
void put(std::vector<std::uint8_t>& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof v);
}

template <typename T>
std::vector<std::uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<std::uint8_t> out(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
  return out;
}

}  // namespace

Status verify_bytes(const std::vector<std::uint8_t>& bytes, ModelView* out, Diagnostic* diag) {
  Dims dims;
  const Status st = peek_dims(bytes.data(), bytes.size(), &dims);
  if (st != Status::kOk) return st;
  std::vector<float> ws(verify_workspace_floats(dims.observed));
  return verify(bytes.data(), bytes.size(), nullptr, ws.data(), ws.size(), out, diag);
}

std::string tag_text(std::uint32_t tag) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((tag >> (8 * i)) & 0xFFu);
    s[static_cast<std::size_t>(i)] = (c >= 32 && c < 127) ? c : '?';
  }
  return s;
}

std::string error_text(Status st, const Diagnostic& diag) {
  std::string s = std::string(status_name(st)) + ": " + status_message(st);
  if (diag.tag != 0) {
    s += " (section " + tag_text(diag.tag) + ", index " + std::to_string(diag.index) + ")";
  }
  return s;
}

void Writer::add_f32(std::uint32_t t, std::uint32_t index, std::uint32_t rows, std::uint32_t cols,
                     const std::vector<float>& values, bool mandatory) {
  if (values.size() != static_cast<std::size_t>(rows) * cols) {
    throw std::invalid_argument("blob writer: float section size does not match its shape");
  }
  sections_.push_back({t, index, rows, cols, ElementType::kFloat32, mandatory, bytes_of(values)});
}

void Writer::add_u32(std::uint32_t t, std::uint32_t index, std::uint32_t rows, std::uint32_t cols,
                     const std::vector<std::uint32_t>& values, bool mandatory) {
  if (values.size() != static_cast<std::size_t>(rows) * cols) {
    throw std::invalid_argument("blob writer: u32 section size does not match its shape");
  }
  sections_.push_back({t, index, rows, cols, ElementType::kUint32, mandatory, bytes_of(values)});
}

void Writer::add_strings(std::uint32_t t, std::uint32_t index, const std::vector<std::string>& s,
                         bool mandatory) {
  std::vector<std::uint8_t> payload;
  for (const auto& str : s) {
    if (str.find('\0') != std::string::npos) {
      throw std::invalid_argument("blob writer: a string contains NUL");
    }
    payload.insert(payload.end(), str.begin(), str.end());
    payload.push_back(0);
  }
  sections_.push_back({t, index, static_cast<std::uint32_t>(s.size()), 0, ElementType::kStrings,
                       mandatory, std::move(payload)});
}

std::vector<std::uint8_t> Writer::finish(const Dims& dims) const {
  if (sections_.size() > kMaxSections)
    throw std::invalid_argument("blob writer: too many sections");
  auto align = [](std::size_t x) { return (x + kAlignment - 1) / kAlignment * kAlignment; };
  const std::size_t table = kHeaderSize;
  std::size_t pos = align(table + sections_.size() * kSectionEntrySize);
  std::vector<std::size_t> offsets;
  for (const auto& s : sections_) {
    offsets.push_back(pos);
    pos = align(pos + s.payload.size());
  }
  // The last section needs no padding after it.
  std::size_t total = table + sections_.size() * kSectionEntrySize;
  if (!sections_.empty()) total = offsets.back() + sections_.back().payload.size();
  if (total > 0xFFFFFFFFu) throw std::invalid_argument("blob writer: model larger than 4 GiB");
  std::vector<std::uint8_t> b(total, 0);

  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const auto& s = sections_[i];
    if (!s.payload.empty()) std::memcpy(b.data() + offsets[i], s.payload.data(), s.payload.size());
    const std::size_t e = table + i * kSectionEntrySize;
    put<std::uint32_t>(b, e + sec::kTag, s.tag);
    put<std::uint16_t>(b, e + sec::kType, static_cast<std::uint16_t>(s.type));
    put<std::uint16_t>(b, e + sec::kFlags, s.mandatory ? kSectionMandatory : std::uint16_t{0});
    put<std::uint32_t>(b, e + sec::kOffset, static_cast<std::uint32_t>(offsets[i]));
    put<std::uint32_t>(b, e + sec::kSize, static_cast<std::uint32_t>(s.payload.size()));
    put<std::uint32_t>(b, e + sec::kRows, s.rows);
    put<std::uint32_t>(b, e + sec::kCols, s.cols);
    put<std::uint32_t>(b, e + sec::kIndex, s.index);
    put<std::uint32_t>(b, e + sec::kCrc, crc32(s.payload.data(), s.payload.size()));
  }
  std::memcpy(b.data() + hdr::kMagic, kMagic, sizeof kMagic);
  put<std::uint16_t>(b, hdr::kMajor, kVersionMajor);
  put<std::uint16_t>(b, hdr::kMinor, kVersionMinor);
  put<std::uint32_t>(b, hdr::kHeaderSize, kHeaderSize);
  put<std::uint32_t>(b, hdr::kTotalSize, static_cast<std::uint32_t>(total));
  put<std::uint32_t>(b, hdr::kScalarType, static_cast<std::uint32_t>(ScalarType::kFloat32));
  put<std::uint32_t>(b, hdr::kNumClasses, dims.classes);
  put<std::uint32_t>(b, hdr::kObserved, dims.observed);
  put<std::uint32_t>(b, hdr::kControlled, dims.controlled);
  put<std::uint32_t>(b, hdr::kBasis, dims.basis);
  put<std::uint32_t>(b, hdr::kMembers, dims.members);
  put<std::uint32_t>(b, hdr::kLdaRank, dims.lda_rank);
  put<std::uint32_t>(b, hdr::kSectionCount, static_cast<std::uint32_t>(sections_.size()));
  put<std::uint32_t>(b, hdr::kTableOffset, static_cast<std::uint32_t>(table));
  put<std::uint32_t>(b, hdr::kTableCrc,
                     crc32(b.data() + table, sections_.size() * kSectionEntrySize));
  put<std::uint32_t>(b, hdr::kHeaderCrc, crc32(b.data(), hdr::kHeaderCrc));
  return b;
}

}  // namespace bbip::blob
