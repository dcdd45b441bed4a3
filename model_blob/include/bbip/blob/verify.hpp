// Blob verifier and typed read-only views (firmware side: no heap, no exceptions, bounded loops).
//
//   bbip::blob::ModelView view;
//   bbip::blob::Diagnostic diag;
//   const auto st = bbip::blob::verify(data, size, &expected_dims, workspace, n, &view, &diag);
//   if (st != bbip::blob::Status::kOk) -> refuse to run; status_message(st), diag.tag/index say
//   what and where.
//
// Nothing is trusted before it is checked: header CRC before header fields, table CRC before the
// table, bounds/alignment/overlap/shape before any payload is read, payload CRC before values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "bbip/blob/format.hpp"

namespace bbip::blob {

inline constexpr std::uint32_t kMaxClasses = 16;

enum class Status : std::uint8_t {
  kOk = 0,
  kShortBuffer,               // smaller than the header
  kBadMagic,                  // not a bbip model
  kUnsupportedMajor,          // a major version this firmware does not read
  kHeaderCrcMismatch,         // header corrupted
  kBadHeader,                 // header size or scalar type not supported, zero/too many classes
  kSizeMismatch,              // total size != buffer size (truncated, or trailing bytes)
  kTableOutOfBounds,          // section table outside the blob, misaligned, or too many sections
  kTableCrcMismatch,          // section table corrupted
  kSectionOutOfBounds,        // a section's bytes lie outside the blob
  kSectionMisaligned,         // a section's offset is not 16-byte aligned
  kSectionOverlap,            // a section overlaps the header, the table or another section
  kSectionWrongSize,          // size does not match rows x cols of its element type
  kSectionCrcMismatch,        // a section's payload corrupted
  kUnknownMandatorySection,   // a mandatory section this firmware does not know
  kDuplicateSection,          // the same (tag, index) twice
  kMissingSection,            // a required section is absent
  kInconsistentDims,          // a section's shape disagrees with the dimensions
  kDimensionMismatch,         // the model's dimensions differ from what the caller expects
  kNonFiniteValue,            // NaN or Inf in a float section
  kInvalidValue,              // a negative variance, a non-positive basis width, bad strings,
                              // a safety model that does not hold together
  kPriorsNotNormalised,       // class priors negative or not summing to 1
  kNoiseNotPositiveDefinite,  // R not symmetric positive definite, or Q not symmetric PSD
  kWorkspaceTooSmall,         // the caller's workspace cannot hold the R check
  kNonZeroPadding,            // a byte outside the header, the table and every section is not 0
};

const char* status_name(Status s);
const char* status_message(Status s);

// Where a failure was found (0 when not section-specific).
struct Diagnostic {
  std::uint32_t tag = 0;
  std::uint32_t index = 0;
};

struct Dims {
  std::uint32_t classes = 0;
  std::uint32_t observed = 0;
  std::uint32_t controlled = 0;
  std::uint32_t basis = 0;
  std::uint32_t members = 0;  // sum over classes
  std::uint32_t lda_rank = 0;
  std::uint32_t dofs() const { return observed + controlled; }
  std::uint32_t state() const { return state::size(dofs(), basis); }
};

// What the caller (the firmware, with its compile-time dimensions) requires. Members per class
// are checked when `members_per_class` is not null.
struct Expected {
  Dims dims;
  const std::uint32_t* members_per_class = nullptr;
};

// A rows x cols row-major array inside the blob; every element read with memcpy.
template <typename T>
class ArrayView {
 public:
  ArrayView() = default;
  ArrayView(const std::uint8_t* data, std::uint32_t rows, std::uint32_t cols)
      : data_(data), rows_(rows), cols_(cols) {}
  T operator()(std::uint32_t r, std::uint32_t c) const {
    T v;
    std::memcpy(&v, data_ + (static_cast<std::size_t>(r) * cols_ + c) * sizeof(T), sizeof(T));
    return v;
  }
  T operator[](std::uint32_t i) const {
    T v;
    std::memcpy(&v, data_ + static_cast<std::size_t>(i) * sizeof(T), sizeof(T));
    return v;
  }
  // The bytes of element (r, c), for readers that memcpy several elements at once (the caller
  // keeps them inside the row).
  const std::uint8_t* bytes(std::uint32_t r, std::uint32_t c) const {
    return data_ + (static_cast<std::size_t>(r) * cols_ + c) * sizeof(T);
  }
  // n consecutive values of row r from column c (the caller keeps c + n <= cols).
  void copy_row(std::uint32_t r, std::uint32_t c, std::uint32_t n, T* out) const {
    std::memcpy(out, data_ + (static_cast<std::size_t>(r) * cols_ + c) * sizeof(T),
                static_cast<std::size_t>(n) * sizeof(T));
  }
  std::uint32_t rows() const { return rows_; }
  std::uint32_t cols() const { return cols_; }
  std::uint32_t size() const { return rows_ * cols_; }
  bool empty() const { return data_ == nullptr; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::uint32_t rows_ = 0;
  std::uint32_t cols_ = 0;
};

// `count` NUL-terminated strings (validated by the verifier).
class StringsView {
 public:
  StringsView() = default;
  StringsView(const char* data, std::uint32_t size, std::uint32_t count)
      : data_(data), size_(size), count_(count) {}
  std::uint32_t count() const { return count_; }
  // The i-th string, or "" when out of range. O(size) walk, bounded by the section size.
  const char* at(std::uint32_t i) const;

 private:
  const char* data_ = nullptr;
  std::uint32_t size_ = 0;
  std::uint32_t count_ = 0;
};

struct ModelView {
  std::uint16_t major = 0;
  std::uint16_t minor = 0;
  std::uint32_t model_id = 0;  // CRC-32 of the section table: changes with any content
  Dims dims;
  std::uint32_t members_per_class[kMaxClasses] = {};
  StringsView class_names;                 // C (the first C strings of NAME)
  StringsView dof_names;                   // Do + Dc, observed first (the rest of NAME)
  StringsView metadata;                    // optional "key=value" lines; count 0 when absent
  ArrayView<float> basis;                  // 1 x (B + 1): centres, then the width (variance)
  ArrayView<float> ensemble[kMaxClasses];  // E_c x state
  // C x 5 per class: class prior, phase mean, phase variance, phase-velocity mean and variance.
  ArrayView<float> priors;
  ArrayView<float> measurement_noise;  // Do x Do (R)
  ArrayView<float> process_noise;      // 2 x 2 (Q, phase block)
  ArrayView<float> lda_mean;           // 1 x Do
  ArrayView<float> lda_projection;     // Do x k
  ArrayView<float> lda_coef;           // C x k
  ArrayView<float> lda_intercept;      // 1 x C
  // Since format 1.1, optional (empty() when absent): Do x Do noise of one frame in the class
  // evidence (the basis-fit residual; R is that inflated for the update).
  ArrayView<float> evidence_noise;
  // Since format 1.2 (TICK): the rate the model ticks at, Hz; kDefaultTickRateHz when absent.
  float tick_rate_hz = kDefaultTickRateHz;
  // Since format 1.3, optional (empty() when absent): the safety model (format.hpp, namespace
  // safety). keepout_dofs is empty when the model has no keep-out sphere.
  ArrayView<float> robot_joints;             // Dc x 20 (ROBO)
  ArrayView<float> capsules;                 // N x 9 (CAPS)
  ArrayView<std::uint32_t> collision_pairs;  // P x 2 (CPAI)
  ArrayView<float> safety_params;            // 1 x 3 (SAFE)
  ArrayView<std::uint32_t> keepout_dofs;     // 1 x 3 (KEEP)
  bool has_safety() const { return !robot_joints.empty(); }
};

// Workspace the verifier needs (floats) for a model with `observed` observed DoFs.
constexpr std::size_t verify_workspace_floats(std::uint32_t observed) {
  return static_cast<std::size_t>(observed) * observed;
}

// Verifies `size` bytes at `data`. `expected` may be null (host tools: accept any dimensions).
// `workspace` must hold verify_workspace_floats(Do) floats. On kOk, `out` is filled; on any
// other status `out` is left unusable and `diag` (if not null) says which section.
Status verify(const std::uint8_t* data, std::size_t size, const Expected* expected,
              float* workspace, std::size_t workspace_floats, ModelView* out,
              Diagnostic* diag = nullptr);

// Reads only the header dimensions (after the header checks); for tools that size a workspace.
Status peek_dims(const std::uint8_t* data, std::size_t size, Dims* out);

}  // namespace bbip::blob
