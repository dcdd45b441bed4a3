#include "bbip/blob/verify.hpp"

#include "bbip/fw/gaussian.hpp"

namespace bbip::blob {
namespace {

std::uint16_t rd16(const std::uint8_t* p) {
  std::uint16_t v = 0;
  std::memcpy(&v, p, sizeof v);
  return v;
}
std::uint32_t rd32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, sizeof v);
  return v;
}
float rdf(const std::uint8_t* p) {
  float v = 0.0f;
  std::memcpy(&v, p, sizeof v);
  return v;
}
bool finite(float v) {
  return v == v && v - v == 0.0f;
}

struct Entry {
  std::uint32_t tag, offset, size, rows, cols, index, crc;
  std::uint16_t type, flags;
};

Entry read_entry(const std::uint8_t* p) {
  Entry e{};
  e.tag = rd32(p + sec::kTag);
  e.type = rd16(p + sec::kType);
  e.flags = rd16(p + sec::kFlags);
  e.offset = rd32(p + sec::kOffset);
  e.size = rd32(p + sec::kSize);
  e.rows = rd32(p + sec::kRows);
  e.cols = rd32(p + sec::kCols);
  e.index = rd32(p + sec::kIndex);
  e.crc = rd32(p + sec::kCrc);
  return e;
}

struct Known {
  std::uint32_t tag;
  ElementType type;
  bool per_class;
  bool required;
};
constexpr Known kKnown[] = {
    {tag::kDims, ElementType::kUint32, false, true},
    {tag::kNames, ElementType::kStrings, false, true},
    {tag::kBasis, ElementType::kFloat32, false, true},
    {tag::kEnsemble, ElementType::kFloat32, true, true},
    {tag::kPriors, ElementType::kFloat32, false, true},
    {tag::kMeasurementNoise, ElementType::kFloat32, false, true},
    {tag::kProcessNoise, ElementType::kFloat32, false, true},
    {tag::kLdaMean, ElementType::kFloat32, false, true},
    {tag::kLdaProjection, ElementType::kFloat32, false, true},
    {tag::kLdaCoef, ElementType::kFloat32, false, true},
    {tag::kLdaIntercept, ElementType::kFloat32, false, true},
    {tag::kMetadata, ElementType::kStrings, false, false},
    {tag::kEvidenceNoise, ElementType::kFloat32, false, false},
    {tag::kTickRate, ElementType::kFloat32, false, false},
    {tag::kRobotJoints, ElementType::kFloat32, false, false},
    {tag::kCapsules, ElementType::kFloat32, false, false},
    {tag::kCollisionPairs, ElementType::kUint32, false, false},
    {tag::kSafetyParams, ElementType::kFloat32, false, false},
    {tag::kKeepout, ElementType::kUint32, false, false},
};

// Index in kKnown of a known tag (callers pass only tags from the table).
std::size_t known_index(std::uint32_t t) {
  std::size_t k = 0;
  while (kKnown[k].tag != t)
    ++k;
  return k;
}

const Known* find_known(std::uint32_t t) {
  for (const auto& k : kKnown) {
    if (k.tag == t) return &k;
  }
  return nullptr;
}

// Row i of a flat row-major matrix, for fw::cholesky_in_place.
struct FlatRows {
  float* data;
  std::uint32_t stride;
  float* operator[](int i) const { return data + static_cast<std::size_t>(i) * stride; }
};

// A symmetric positive definite Do x Do matrix: symmetry to 1e-6 relative, then the firmware's
// Cholesky factorisation (firmware/include/bbip/fw/gaussian.hpp) in `L` (Do x Do floats) with
// every pivot positive.
bool positive_definite(const ArrayView<float>& A, std::uint32_t Do, float* L) {
  for (std::uint32_t i = 0; i < Do; ++i) {
    for (std::uint32_t j = 0; j < i; ++j) {
      const float a = A(i, j), b = A(j, i);
      const float scale = (a < 0 ? -a : a) + (b < 0 ? -b : b);
      if ((a - b > 1e-6f * scale) || (b - a > 1e-6f * scale)) return false;
    }
  }
  FlatRows rows{L, Do};
  for (std::uint32_t i = 0; i < Do; ++i) {
    for (std::uint32_t j = 0; j < Do; ++j)
      rows[static_cast<int>(i)][j] = A(i, j);
  }
  return fw::cholesky_in_place<float>(rows, static_cast<int>(Do));
}

Status fail(Status s, Diagnostic* diag, std::uint32_t t = 0, std::uint32_t index = 0) {
  if (diag != nullptr) {
    diag->tag = t;
    diag->index = index;
  }
  return s;
}

// Strings payload: exactly `rows` NUL-terminated strings filling `size` bytes.
bool valid_strings(const std::uint8_t* p, std::uint32_t size, std::uint32_t rows) {
  if (rows == 0) return size == 0;
  if (size == 0 || p[size - 1] != 0) return false;
  std::uint32_t nuls = 0;
  for (std::uint32_t i = 0; i < size; ++i)
    nuls += (p[i] == 0) ? 1u : 0u;
  return nuls == rows;
}

}  // namespace

const char* StringsView::at(std::uint32_t i) const {
  if (i >= count_) return "";
  std::uint32_t k = 0;
  for (std::uint32_t pos = 0; pos < size_; ++pos) {
    if (k == i) return data_ + pos;
    if (data_[pos] == 0) ++k;
  }
  return "";
}

namespace {
struct StatusText {
  const char* name;
  const char* message;
};
// In the order of Status.
constexpr StatusText kStatusText[] = {
    {"ok", "model verified"},
    {"short_buffer", "buffer is shorter than the 64-byte header"},
    {"bad_magic", "not a bbip model (bad magic)"},
    {"unsupported_major_version", "unsupported major format version"},
    {"header_crc_mismatch", "header CRC mismatch (corrupted header)"},
    {"bad_header", "unsupported header size, scalar type or class count"},
    {"size_mismatch",
     "total size in the header differs from the buffer size (truncated or trailing bytes)"},
    {"table_out_of_bounds", "section table out of bounds, misaligned or too long"},
    {"table_crc_mismatch", "section table CRC mismatch (corrupted table)"},
    {"section_out_of_bounds", "a section lies outside the blob"},
    {"section_misaligned", "a section is not 16-byte aligned"},
    {"section_overlap", "a section overlaps the header, the table or another section"},
    {"section_wrong_size", "a section's size does not match its shape"},
    {"section_crc_mismatch", "a section's CRC does not match its payload (corrupted data)"},
    {"unknown_mandatory_section", "unknown mandatory section (model needs a newer firmware)"},
    {"duplicate_section", "a section appears twice"},
    {"missing_section", "a required section is missing"},
    {"inconsistent_dims", "a section's shape disagrees with the model dimensions"},
    {"dimension_mismatch", "model dimensions differ from the ones this firmware was built for"},
    {"non_finite_value", "NaN or Inf in the model"},
    {"invalid_value", "invalid value (negative variance, non-positive basis width or bad names)"},
    {"priors_not_normalised", "class priors are negative or do not sum to 1"},
    {"noise_not_positive_definite",
     "measurement noise R is not symmetric positive definite, or process noise Q not "
     "symmetric positive semidefinite"},
    {"workspace_too_small", "verifier workspace too small for this model"},
    {"non_zero_padding",
     "a byte between the sections (alignment padding, covered by no CRC) is not zero"},
};
static_assert(sizeof kStatusText / sizeof kStatusText[0] ==
                  static_cast<std::size_t>(Status::kNonZeroPadding) + 1,
              "one text per status");

const StatusText* text_of(Status s) {
  const auto i = static_cast<std::size_t>(s);
  return i < sizeof kStatusText / sizeof kStatusText[0] ? &kStatusText[i] : nullptr;
}
}  // namespace

const char* status_name(Status s) {
  const StatusText* t = text_of(s);
  return t != nullptr ? t->name : "unknown_status";
}

const char* status_message(Status s) {
  const StatusText* t = text_of(s);
  return t != nullptr ? t->message : "unknown status";
}

Status peek_dims(const std::uint8_t* data, std::size_t size, Dims* out) {
  if (data == nullptr || size < kHeaderSize) return Status::kShortBuffer;
  if (std::memcmp(data + hdr::kMagic, kMagic, sizeof kMagic) != 0) return Status::kBadMagic;
  if (rd16(data + hdr::kMajor) != kVersionMajor) return Status::kUnsupportedMajor;
  if (crc32(data, hdr::kHeaderCrc) != rd32(data + hdr::kHeaderCrc)) {
    return Status::kHeaderCrcMismatch;
  }
  out->classes = rd32(data + hdr::kNumClasses);
  out->observed = rd32(data + hdr::kObserved);
  out->controlled = rd32(data + hdr::kControlled);
  out->basis = rd32(data + hdr::kBasis);
  out->members = rd32(data + hdr::kMembers);
  out->lda_rank = rd32(data + hdr::kLdaRank);
  return Status::kOk;
}

namespace {

constexpr std::size_t kKnownCount = sizeof kKnown / sizeof kKnown[0];

// The section table, once its bounds and CRC have been checked.
struct Table {
  const std::uint8_t* data = nullptr;
  std::uint32_t total = 0, count = 0, offset = 0, end = 0;
  Entry at(std::uint32_t i) const {
    return read_entry(data + offset + static_cast<std::size_t>(i) * kSectionEntrySize);
  }
};

// Where the sections this version knows are (after locate_sections()).
struct Located {
  bool have[kKnownCount] = {};
  Entry found[kKnownCount] = {};
  bool have_ensemble[kMaxClasses] = {};
  Entry ensemble[kMaxClasses] = {};
  const Entry& entry(std::uint32_t t) const { return found[known_index(t)]; }
  bool has(std::uint32_t t) const { return have[known_index(t)]; }
  bool shape(std::uint32_t t, std::uint32_t rows, std::uint32_t cols) const {
    const Entry& e = entry(t);
    return e.rows == rows && e.cols == cols;
  }
};

// Header fields the dimensions do not cover, the total size, the table's bounds and CRC.
Status check_header(const std::uint8_t* data, std::size_t size, const Dims& d, Table* t,
                    Diagnostic* diag) {
  if (rd32(data + hdr::kHeaderSize) != kHeaderSize ||
      rd32(data + hdr::kScalarType) != static_cast<std::uint32_t>(ScalarType::kFloat32) ||
      d.classes == 0 || d.classes > kMaxClasses || d.observed == 0 || d.basis == 0 ||
      d.members == 0 || d.lda_rank >= d.classes || d.lda_rank > d.observed || d.observed > 4096 ||
      d.controlled > 4096 || d.basis > 4096) {
    return fail(Status::kBadHeader, diag);
  }
  const std::uint32_t total = rd32(data + hdr::kTotalSize);
  if (total != size) return fail(Status::kSizeMismatch, diag);
  const std::uint32_t count = rd32(data + hdr::kSectionCount);
  const std::uint32_t table = rd32(data + hdr::kTableOffset);
  if (count > kMaxSections || table < kHeaderSize || table % 4 != 0 ||
      static_cast<std::uint64_t>(table) + static_cast<std::uint64_t>(count) * kSectionEntrySize >
          total) {
    return fail(Status::kTableOutOfBounds, diag);
  }
  if (crc32(data + table, static_cast<std::size_t>(count) * kSectionEntrySize) !=
      rd32(data + hdr::kTableCrc)) {
    return fail(Status::kTableCrcMismatch, diag);
  }
  *t = Table{data, total, count, table, table + count * kSectionEntrySize};
  return Status::kOk;
}

// Every byte that no CRC covers, outside the header, the table and every section (the alignment
// padding), is zero: so a flipped bit anywhere in a blob is found. The covered spans are disjoint
// (check_sections); after the end of each, up to the start of the next (or the blob's end), every
// byte must be 0. At most kMaxSections + 2 spans, each compared with every other.
Status check_padding(const Table& t, Diagnostic* diag) {
  auto next_start = [&t](std::uint32_t from) {
    std::uint32_t next = t.total;
    if (t.offset >= from && t.offset < next) next = t.offset;
    for (std::uint32_t j = 0; j < t.count; ++j) {
      const Entry f = t.at(j);
      if (f.size > 0 && f.offset >= from && f.offset < next) next = f.offset;
    }
    return next;
  };
  auto zeros = [&t](std::uint32_t from, std::uint32_t to) {
    for (std::uint32_t b = from; b < to; ++b) {
      if (t.data[b] != 0) return false;
    }
    return true;
  };
  if (!zeros(kHeaderSize, next_start(kHeaderSize)) || !zeros(t.end, next_start(t.end))) {
    return fail(Status::kNonZeroPadding, diag);
  }
  for (std::uint32_t i = 0; i < t.count; ++i) {
    const Entry e = t.at(i);
    if (e.size == 0) continue;
    const std::uint32_t end = e.offset + e.size;
    if (!zeros(end, next_start(end))) return fail(Status::kNonZeroPadding, diag, e.tag, e.index);
  }
  return Status::kOk;
}

// Structure of every section: bounds, alignment, size vs shape, overlap, duplicates, CRC.
Status check_sections(const Table& t, Diagnostic* diag) {
  for (std::uint32_t i = 0; i < t.count; ++i) {
    const Entry e = t.at(i);
    if (static_cast<std::uint64_t>(e.offset) + e.size > t.total) {
      return fail(Status::kSectionOutOfBounds, diag, e.tag, e.index);
    }
    if (e.offset % kAlignment != 0) return fail(Status::kSectionMisaligned, diag, e.tag, e.index);
    if (e.size > 0 && (e.offset < t.end && e.offset + e.size > t.offset)) {
      return fail(Status::kSectionOverlap, diag, e.tag, e.index);
    }
    if (e.size > 0 && e.offset < kHeaderSize) {
      return fail(Status::kSectionOverlap, diag, e.tag, e.index);
    }
    const Known* k = find_known(e.tag);
    if (k == nullptr) {
      if ((e.flags & kSectionMandatory) != 0) {
        return fail(Status::kUnknownMandatorySection, diag, e.tag, e.index);
      }
      continue;  // an optional section from a newer minor version: skipped
    }
    if (e.type != static_cast<std::uint16_t>(k->type)) {
      return fail(Status::kSectionWrongSize, diag, e.tag, e.index);
    }
    if (k->type == ElementType::kStrings) {
      if (e.cols != 0) return fail(Status::kSectionWrongSize, diag, e.tag, e.index);
    } else {
      const std::uint64_t want = static_cast<std::uint64_t>(e.rows) * e.cols * 4u;
      if (want != e.size) return fail(Status::kSectionWrongSize, diag, e.tag, e.index);
    }
    for (std::uint32_t j = 0; j < i; ++j) {
      const Entry f = t.at(j);
      if (f.tag == e.tag && f.index == e.index) {
        return fail(Status::kDuplicateSection, diag, e.tag, e.index);
      }
      if (e.size > 0 && f.size > 0 && e.offset < f.offset + f.size &&
          f.offset < e.offset + e.size) {
        return fail(Status::kSectionOverlap, diag, e.tag, e.index);
      }
    }
    if (crc32(t.data + e.offset, e.size) != e.crc) {
      return fail(Status::kSectionCrcMismatch, diag, e.tag, e.index);
    }
  }
  return check_padding(t, diag);
}

// The sections this version needs, each once (the ensembles once per class).
Status locate_sections(const Table& t, const Dims& d, Located* l, Diagnostic* diag) {
  for (std::uint32_t i = 0; i < t.count; ++i) {
    const Entry e = t.at(i);
    for (std::size_t k = 0; k < kKnownCount; ++k) {
      if (kKnown[k].tag != e.tag) continue;
      if (kKnown[k].per_class) {
        if (e.index >= d.classes) return fail(Status::kInconsistentDims, diag, e.tag, e.index);
        l->have_ensemble[e.index] = true;
        l->ensemble[e.index] = e;
      } else {
        if (e.index != 0) return fail(Status::kInconsistentDims, diag, e.tag, e.index);
        l->have[k] = true;
        l->found[k] = e;
      }
    }
  }
  for (std::size_t k = 0; k < kKnownCount; ++k) {
    if (kKnown[k].required && !kKnown[k].per_class && !l->have[k]) {
      return fail(Status::kMissingSection, diag, kKnown[k].tag);
    }
  }
  for (std::uint32_t c = 0; c < d.classes; ++c) {
    if (!l->have_ensemble[c]) return fail(Status::kMissingSection, diag, tag::kEnsemble, c);
  }
  return Status::kOk;
}

// Every section's shape against the dimensions (DIMS = [C, Do, Dc, B, k, E_0 .. E_{C-1}] must
// agree with the header), and the names.
Status check_shapes(const std::uint8_t* data, const Dims& d, const Located& l, ModelView* v,
                    Diagnostic* diag) {
  const std::uint32_t nclasses = d.classes;
  {
    const Entry& e = l.entry(tag::kDims);
    if (e.rows != 1 || e.cols != 5 + nclasses) {
      return fail(Status::kInconsistentDims, diag, tag::kDims);
    }
    const std::uint8_t* p = data + e.offset;
    if (rd32(p) != d.classes || rd32(p + 4) != d.observed || rd32(p + 8) != d.controlled ||
        rd32(p + 12) != d.basis || rd32(p + 16) != d.lda_rank) {
      return fail(Status::kInconsistentDims, diag, tag::kDims);
    }
    std::uint64_t sum = 0;
    for (std::uint32_t c = 0; c < nclasses; ++c) {
      v->members_per_class[c] = rd32(p + 20 + static_cast<std::size_t>(c) * 4u);
      if (v->members_per_class[c] == 0) return fail(Status::kInconsistentDims, diag, tag::kDims);
      sum += v->members_per_class[c];
    }
    if (sum != d.members) return fail(Status::kInconsistentDims, diag, tag::kDims);
  }
  const std::uint32_t S = d.state();
  const std::uint32_t k = d.lda_rank;
  const std::uint32_t Do = d.observed;
  for (std::uint32_t c = 0; c < nclasses; ++c) {
    if (l.ensemble[c].rows != v->members_per_class[c] || l.ensemble[c].cols != S) {
      return fail(Status::kInconsistentDims, diag, tag::kEnsemble, c);
    }
  }
  const struct {
    std::uint32_t t, rows, cols;
  } shapes[] = {
      {tag::kBasis, 1, d.basis + 1},    {tag::kPriors, nclasses, prior::kColumns},
      {tag::kMeasurementNoise, Do, Do}, {tag::kProcessNoise, 2, 2},
      {tag::kLdaMean, 1, Do},           {tag::kLdaProjection, Do, k},
      {tag::kLdaCoef, nclasses, k},     {tag::kLdaIntercept, 1, nclasses},
  };
  for (const auto& s : shapes) {
    if (!l.shape(s.t, s.rows, s.cols)) return fail(Status::kInconsistentDims, diag, s.t);
  }
  if (l.has(tag::kEvidenceNoise) && !l.shape(tag::kEvidenceNoise, Do, Do)) {
    return fail(Status::kInconsistentDims, diag, tag::kEvidenceNoise);
  }
  if (l.has(tag::kTickRate) && !l.shape(tag::kTickRate, 1, 1)) {
    return fail(Status::kInconsistentDims, diag, tag::kTickRate);
  }
  {
    // The safety model: ROBO, CAPS, CPAI and SAFE together or not at all; KEEP only with them.
    const std::uint32_t parts[] = {tag::kRobotJoints, tag::kCapsules, tag::kCollisionPairs,
                                   tag::kSafetyParams};
    bool any = l.has(tag::kKeepout);
    for (const std::uint32_t p : parts)
      any = any || l.has(p);
    if (any) {
      for (const std::uint32_t p : parts) {
        if (!l.has(p)) return fail(Status::kMissingSection, diag, p);
      }
      const Entry& caps = l.entry(tag::kCapsules);
      const Entry& pairs = l.entry(tag::kCollisionPairs);
      if (d.controlled == 0 || !l.shape(tag::kRobotJoints, d.controlled, safety::kJointColumns)) {
        return fail(Status::kInconsistentDims, diag, tag::kRobotJoints);
      }
      if (caps.rows == 0 || caps.rows > safety::kMaxCapsules ||
          caps.cols != static_cast<std::uint32_t>(safety::kCapsuleColumns)) {
        return fail(Status::kInconsistentDims, diag, tag::kCapsules);
      }
      if (pairs.rows > safety::kMaxPairs || pairs.cols != 2) {
        return fail(Status::kInconsistentDims, diag, tag::kCollisionPairs);
      }
      if (!l.shape(tag::kSafetyParams, 1, safety::kParamColumns)) {
        return fail(Status::kInconsistentDims, diag, tag::kSafetyParams);
      }
      if (l.has(tag::kKeepout) && !l.shape(tag::kKeepout, 1, 3)) {
        return fail(Status::kInconsistentDims, diag, tag::kKeepout);
      }
    }
  }
  const Entry& ne = l.entry(tag::kNames);
  if (ne.rows != nclasses + d.dofs() || !valid_strings(data + ne.offset, ne.size, ne.rows)) {
    return fail(Status::kInvalidValue, diag, tag::kNames);
  }
  const char* names = reinterpret_cast<const char*>(data + ne.offset);
  std::uint32_t split = 0;  // byte offset of the first DoF name
  for (std::uint32_t seen = 0; split < ne.size && seen < nclasses; ++split) {
    if (names[split] == 0) ++seen;
  }
  v->class_names = StringsView(names, split, nclasses);
  v->dof_names = StringsView(names + split, ne.size - split, d.dofs());
  if (l.has(tag::kMetadata)) {
    const Entry& me = l.entry(tag::kMetadata);
    if (!valid_strings(data + me.offset, me.size, me.rows)) {
      return fail(Status::kInvalidValue, diag, tag::kMetadata);
    }
    v->metadata = StringsView(reinterpret_cast<const char*>(data + me.offset), me.size, me.rows);
  }
  return Status::kOk;
}

// What the caller was built for.
Status check_expected(const Expected* expected, const ModelView& v, Diagnostic* diag) {
  if (expected == nullptr) return Status::kOk;
  const Dims& x = expected->dims;
  const Dims& d = v.dims;
  if (x.classes != d.classes || x.observed != d.observed || x.controlled != d.controlled ||
      x.basis != d.basis || x.members != d.members || x.lda_rank != d.lda_rank) {
    return fail(Status::kDimensionMismatch, diag, tag::kDims);
  }
  if (expected->members_per_class != nullptr) {
    for (std::uint32_t c = 0; c < d.classes; ++c) {
      if (expected->members_per_class[c] != v.members_per_class[c]) {
        return fail(Status::kDimensionMismatch, diag, tag::kDims, c);
      }
    }
  }
  return Status::kOk;
}

// Every float finite; then the views into the sections.
Status check_finite_and_view(const Table& t, const Located& l, ModelView* v, Diagnostic* diag) {
  for (std::uint32_t i = 0; i < t.count; ++i) {
    const Entry e = t.at(i);
    if (e.type != static_cast<std::uint16_t>(ElementType::kFloat32) || find_known(e.tag) == nullptr)
      continue;
    for (std::uint32_t j = 0; j < e.size / 4; ++j) {
      if (!finite(rdf(t.data + e.offset + static_cast<std::size_t>(j) * 4u))) {
        return fail(Status::kNonFiniteValue, diag, e.tag, e.index);
      }
    }
  }
  auto view = [&](std::uint32_t tg) {
    const Entry& e = l.entry(tg);
    return ArrayView<float>(t.data + e.offset, e.rows, e.cols);
  };
  v->basis = view(tag::kBasis);
  v->priors = view(tag::kPriors);
  v->measurement_noise = view(tag::kMeasurementNoise);
  v->process_noise = view(tag::kProcessNoise);
  v->lda_mean = view(tag::kLdaMean);
  v->lda_projection = view(tag::kLdaProjection);
  v->lda_coef = view(tag::kLdaCoef);
  v->lda_intercept = view(tag::kLdaIntercept);
  if (l.has(tag::kEvidenceNoise)) v->evidence_noise = view(tag::kEvidenceNoise);
  if (l.has(tag::kTickRate)) v->tick_rate_hz = view(tag::kTickRate)[0];
  if (l.has(tag::kRobotJoints)) {
    auto view_u32 = [&](std::uint32_t tg) {
      const Entry& e = l.entry(tg);
      return ArrayView<std::uint32_t>(t.data + e.offset, e.rows, e.cols);
    };
    v->robot_joints = view(tag::kRobotJoints);
    v->capsules = view(tag::kCapsules);
    v->collision_pairs = view_u32(tag::kCollisionPairs);
    v->safety_params = view(tag::kSafetyParams);
    if (l.has(tag::kKeepout)) v->keepout_dofs = view_u32(tag::kKeepout);
  }
  for (std::uint32_t c = 0; c < v->dims.classes; ++c) {
    const Entry& e = l.ensemble[c];
    v->ensemble[c] = ArrayView<float>(t.data + e.offset, e.rows, e.cols);
  }
  return Status::kOk;
}

bool is_integer(float v, float lo, float hi) {
  return v >= lo && v <= hi && static_cast<float>(static_cast<int>(v)) == v;
}
float absf(float v) {
  return v < 0.0f ? -v : v;
}

// The safety model holds together: chains in order, rotations orthonormal and axes unit (to 1e-4),
// limits ordered and positive, capsules on links that exist, pairs that name two capsules.
Status check_safety(const ModelView& v, Diagnostic* diag) {
  if (!v.has_safety()) return Status::kOk;
  const ArrayView<float>& J = v.robot_joints;
  std::uint32_t joints_in[safety::kMaxChains] = {};
  std::uint32_t chains = 0;
  for (std::uint32_t r = 0; r < J.rows(); ++r) {
    const float c = J(r, safety::kJointChain);
    const auto want = static_cast<float>(chains);  // this row's chain: the same or the next
    if (!(c == want - 1.0f || c == want) || !is_integer(c, 0.0f, safety::kMaxChains - 1.0f)) {
      return fail(Status::kInvalidValue, diag, tag::kRobotJoints, r);
    }
    if (c == want) ++chains;
    ++joints_in[chains - 1];
    float err = 0.0f;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        float dot = 0.0f;
        for (int m = 0; m < 3; ++m)
          dot += J(r, static_cast<std::uint32_t>(safety::kJointRotation + 3 * m + i)) *
                 J(r, static_cast<std::uint32_t>(safety::kJointRotation + 3 * m + k));
        const float e = absf(dot - (i == k ? 1.0f : 0.0f));
        err = e > err ? e : err;
      }
    }
    float n2 = 0.0f;
    for (int i = 0; i < 3; ++i)
      n2 += J(r, static_cast<std::uint32_t>(safety::kJointAxis + i)) *
            J(r, static_cast<std::uint32_t>(safety::kJointAxis + i));
    if (err > 1e-4f || absf(n2 - 1.0f) > 2e-4f ||
        !(J(r, safety::kJointLower) <= J(r, safety::kJointUpper)) ||
        !(J(r, safety::kJointVelocity) > 0.0f) || !(J(r, safety::kJointAcceleration) > 0.0f)) {
      return fail(Status::kInvalidValue, diag, tag::kRobotJoints, r);
    }
  }
  const ArrayView<float>& C = v.capsules;
  for (std::uint32_t r = 0; r < C.rows(); ++r) {
    const float c = C(r, safety::kCapsuleChain);
    const float link = C(r, safety::kCapsuleLink);
    const bool chain_ok = is_integer(c, 0.0f, static_cast<float>(chains) - 1.0f);
    const bool link_ok =
        chain_ok && is_integer(link, 0.0f, static_cast<float>(joints_in[static_cast<int>(c)])) &&
        (link > 0.0f || c == 0.0f);
    if (!link_ok || !(C(r, safety::kCapsuleRadius) >= 0.0f)) {
      return fail(Status::kInvalidValue, diag, tag::kCapsules, r);
    }
  }
  const ArrayView<float>& P = v.safety_params;
  if (!(P[safety::kMargin] >= 0.0f && P[safety::kMargin] < 1.0f) ||
      !(P[safety::kKeepoutRadius] >= 0.0f && P[safety::kKeepoutRadius] < 10.0f) ||
      !is_integer(P[safety::kGjkIterations], 1.0f, static_cast<float>(safety::kMaxGjkIterations))) {
    return fail(Status::kInvalidValue, diag, tag::kSafetyParams);
  }
  const bool keepout = !v.keepout_dofs.empty();
  if (keepout) {
    const ArrayView<std::uint32_t>& K = v.keepout_dofs;
    if (K[0] >= v.dims.observed || K[1] >= v.dims.observed || K[2] >= v.dims.observed ||
        K[0] == K[1] || K[1] == K[2] || K[0] == K[2]) {
      return fail(Status::kInvalidValue, diag, tag::kKeepout);
    }
  }
  const ArrayView<std::uint32_t>& pairs = v.collision_pairs;
  const std::uint32_t last = C.rows() - (keepout ? 0u : 1u);  // the largest index a pair may name
  for (std::uint32_t r = 0; r < pairs.rows(); ++r) {
    if (!(pairs(r, 0) < pairs(r, 1)) || pairs(r, 1) > last) {
      return fail(Status::kInvalidValue, diag, tag::kCollisionPairs, r);
    }
  }
  return Status::kOk;
}

// The values' meaning: a positive basis width, non-negative variances, normalised priors, R (and
// the evidence noise) symmetric positive definite, Q symmetric positive semidefinite.
Status check_values(const ModelView& v, float* workspace, std::size_t workspace_floats,
                    Diagnostic* diag) {
  const Dims& d = v.dims;
  if (!(v.basis[d.basis] > 0.0f)) return fail(Status::kInvalidValue, diag, tag::kBasis);
  if (!(v.tick_rate_hz > 0.0f && v.tick_rate_hz <= kMaxTickRateHz)) {
    return fail(Status::kInvalidValue, diag, tag::kTickRate);
  }
  for (std::uint32_t c = 0; c < d.classes; ++c) {
    if (v.priors(c, prior::kPhaseVariance) < 0.0f || v.priors(c, prior::kVelocityVariance) < 0.0f) {
      return fail(Status::kInvalidValue, diag, tag::kPriors, c);
    }
  }
  float psum = 0.0f;
  for (std::uint32_t c = 0; c < d.classes; ++c) {
    if (v.priors(c, prior::kClass) < 0.0f) {
      return fail(Status::kPriorsNotNormalised, diag, tag::kPriors);
    }
    psum += v.priors(c, prior::kClass);
  }
  if (psum < 1.0f - 1e-5f || psum > 1.0f + 1e-5f) {
    return fail(Status::kPriorsNotNormalised, diag, tag::kPriors);
  }
  // The Cholesky factors go in the caller's workspace.
  const std::uint32_t Do = d.observed;
  if (workspace == nullptr || workspace_floats < verify_workspace_floats(Do)) {
    return fail(Status::kWorkspaceTooSmall, diag, tag::kMeasurementNoise);
  }
  if (!positive_definite(v.measurement_noise, Do, workspace)) {
    return fail(Status::kNoiseNotPositiveDefinite, diag, tag::kMeasurementNoise);
  }
  if (!v.evidence_noise.empty() && !positive_definite(v.evidence_noise, Do, workspace)) {
    return fail(Status::kNoiseNotPositiveDefinite, diag, tag::kEvidenceNoise);
  }
  // The phase block of Q is rank one by construction.
  const auto& Q = v.process_noise;
  const float q00 = Q(0, 0), q01 = Q(0, 1), q10 = Q(1, 0), q11 = Q(1, 1);
  const float qs = (q01 < 0 ? -q01 : q01) + (q10 < 0 ? -q10 : q10);
  if (q00 < 0.0f || q11 < 0.0f || q01 - q10 > 1e-6f * qs || q10 - q01 > 1e-6f * qs ||
      q00 * q11 - q01 * q10 < -1e-6f * (q00 * q11 + q01 * q10)) {
    return fail(Status::kNoiseNotPositiveDefinite, diag, tag::kProcessNoise);
  }
  return check_safety(v, diag);
}

}  // namespace

// In the order the header comment promises: nothing is read before the check that guards it.
Status verify(const std::uint8_t* data, std::size_t size, const Expected* expected,
              float* workspace, std::size_t workspace_floats, ModelView* out, Diagnostic* diag) {
  if (diag != nullptr) *diag = Diagnostic{};
  ModelView v;
  Table table;
  Located located;
  Status st = peek_dims(data, size, &v.dims);
  if (st != Status::kOk) return fail(st, diag);
  st = check_header(data, size, v.dims, &table, diag);
  if (st == Status::kOk) st = check_sections(table, diag);
  if (st == Status::kOk) st = locate_sections(table, v.dims, &located, diag);
  if (st == Status::kOk) st = check_shapes(data, v.dims, located, &v, diag);
  if (st == Status::kOk) st = check_expected(expected, v, diag);
  if (st == Status::kOk) st = check_finite_and_view(table, located, &v, diag);
  if (st == Status::kOk) st = check_values(v, workspace, workspace_floats, diag);
  if (st != Status::kOk) return st;
  v.major = rd16(data + hdr::kMajor);
  v.minor = rd16(data + hdr::kMinor);
  v.model_id = rd32(data + hdr::kTableCrc);
  *out = v;
  return Status::kOk;
}

}  // namespace bbip::blob
