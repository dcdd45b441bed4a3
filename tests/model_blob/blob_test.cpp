// The model blob: round trip, and one test for every verifier status.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/blob/writer.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/model.hpp"

namespace {

namespace b = bbip::blob;
using bbip::host::TrainedModel;
using Bytes = std::vector<std::uint8_t>;

// A small model with every section filled with recognisable values.
TrainedModel small_model(int classes = 2, int Do = 2, int Dc = 1, int B = 3) {
  TrainedModel m;
  for (int c = 0; c < classes; ++c)
    m.class_names.push_back("class" + std::to_string(c));
  for (int i = 0; i < Do; ++i)
    m.observed_names.push_back("obs" + std::to_string(i));
  for (int i = 0; i < Dc; ++i)
    m.controlled_names.push_back("ctl" + std::to_string(i));
  m.basis = B;
  m.basis_centres = Eigen::VectorXd::LinSpaced(B, 0.0, 1.01);
  m.basis_width = 0.012;
  const int S = 2 + (Do + Dc) * B;
  for (int c = 0; c < classes; ++c) {
    Eigen::MatrixXd e(3 + c, S);
    for (int r = 0; r < e.rows(); ++r) {
      for (int k = 0; k < S; ++k)
        e(r, k) = 0.001 * (100 * c + 10 * r + k);
    }
    m.ensembles.push_back(e);
  }
  m.class_priors = Eigen::VectorXd::Constant(classes, 1.0 / classes);
  m.phase_priors = Eigen::MatrixXd(classes, 4);
  for (int c = 0; c < classes; ++c)
    m.phase_priors.row(c) << 0.0, 1e-4, 0.004 + 0.001 * c, 1e-7;
  m.measurement_noise = Eigen::MatrixXd::Identity(Do, Do) * 1e-5;
  m.measurement_noise(0, Do - 1) = m.measurement_noise(Do - 1, 0) = Do > 1 ? 2e-6 : 1e-5;
  m.evidence_noise = Eigen::MatrixXd::Identity(Do, Do) * 3e-8;
  m.process_noise << 0.25e-7, 0.5e-7, 0.5e-7, 1e-7;
  const int k = classes - 1;
  m.lda.mean = Eigen::VectorXd::LinSpaced(Do, 0.1, 0.2);
  m.lda.projection = Eigen::MatrixXd::Constant(Do, k, 0.5);
  m.lda.coef = Eigen::MatrixXd::Constant(classes, k, -0.25);
  m.lda.intercept = Eigen::VectorXd::Constant(classes, std::log(1.0 / classes));
  m.metadata = {"trainer=test"};
  return m;
}

b::Status check(const Bytes& bytes, const b::Expected* expected = nullptr,
                b::Diagnostic* diag = nullptr, std::size_t ws_floats = 1024) {
  std::vector<float> ws(ws_floats);
  b::ModelView v;
  return b::verify(bytes.data(), bytes.size(), expected, ws.data(), ws.size(), &v, diag);
}

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::uint32_t get32(const Bytes& bytes, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}
void put32(Bytes& bytes, std::size_t at, std::uint32_t v) {
  std::memcpy(bytes.data() + at, &v, 4);
}
void put16(Bytes& bytes, std::size_t at, std::uint16_t v) {
  std::memcpy(bytes.data() + at, &v, 2);
}

// Recomputes the table and header CRCs, so a corruption reaches the check behind them.
void reseal(Bytes& bytes) {
  const std::uint32_t n = get32(bytes, b::hdr::kSectionCount);
  const std::uint32_t table = get32(bytes, b::hdr::kTableOffset);
  put32(bytes, b::hdr::kTableCrc, b::crc32(bytes.data() + table, n * b::kSectionEntrySize));
  put32(bytes, b::hdr::kHeaderCrc, b::crc32(bytes.data(), b::hdr::kHeaderCrc));
}
// Recomputes one section's CRC (after editing its payload), then reseals.
void reseal_section(Bytes& bytes, std::size_t entry) {
  const std::uint32_t off = get32(bytes, entry + b::sec::kOffset);
  const std::uint32_t size = get32(bytes, entry + b::sec::kSize);
  put32(bytes, entry + b::sec::kCrc, b::crc32(bytes.data() + off, size));
  reseal(bytes);
}
// Table entry of the section with `t` (and index).
std::size_t entry_of(const Bytes& bytes, std::uint32_t t, std::uint32_t index = 0) {
  const std::uint32_t n = get32(bytes, b::hdr::kSectionCount);
  const std::uint32_t table = get32(bytes, b::hdr::kTableOffset);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::size_t e = table + i * b::kSectionEntrySize;
    if (get32(bytes, e + b::sec::kTag) == t && get32(bytes, e + b::sec::kIndex) == index) return e;
  }
  ADD_FAILURE() << "no section";
  return 0;
}

TEST(Blob, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(b::crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(b::crc32(nullptr, 0), 0u);
}

TEST(Blob, RoundTrip) {
  const TrainedModel m = small_model();
  const Bytes bytes = m.to_blob();
  b::Expected ex;
  ex.dims = m.dims();
  const std::uint32_t members[] = {3, 4};
  ex.members_per_class = members;
  std::vector<float> ws(4);
  b::ModelView v;
  ASSERT_EQ(b::verify(bytes.data(), bytes.size(), &ex, ws.data(), ws.size(), &v), b::Status::kOk);
  EXPECT_EQ(v.major, 1);
  EXPECT_EQ(v.dims.state(), 2u + 3u * 3u);
  EXPECT_STREQ(v.class_names.at(1), "class1");
  EXPECT_STREQ(v.dof_names.at(2), "ctl0");
  EXPECT_STREQ(v.dof_names.at(99), "");
  EXPECT_STREQ(v.metadata.at(0), "trainer=test");
  EXPECT_EQ(v.ensemble[1](3, 5), 0.001f * (100 + 30 + 5));
  const TrainedModel back = TrainedModel::from_view(v);
  EXPECT_EQ(back.class_names, m.class_names);
  EXPECT_EQ(back.controlled_names, m.controlled_names);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_LT((back.ensembles[c] - m.ensembles[c]).cwiseAbs().maxCoeff(), 1e-7);
  }
  EXPECT_NEAR(back.basis_width, 0.012, 1e-9);
  EXPECT_LT((back.lda.projection - m.lda.projection).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((back.measurement_noise - m.measurement_noise).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(v.minor, 3);
  EXPECT_EQ(v.tick_rate_hz, 120.0f);
  EXPECT_EQ(back.tick_rate_hz, 120.0);
  ASSERT_FALSE(v.evidence_noise.empty());
  EXPECT_LT((back.evidence_noise - m.evidence_noise).cwiseAbs().maxCoeff(), 1e-14);
  // Byte-identical when written again.
  EXPECT_EQ(m.to_blob(), bytes);
  // Every section 16-byte aligned.
  const std::uint32_t n = get32(bytes, b::hdr::kSectionCount);
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_EQ(get32(bytes, 64 + i * 32 + b::sec::kOffset) % 16, 0u);
  }
}

// The format's own bytes stay about 1 KiB: 1,004 in format 1.1, 1,048 in 1.2 (TICK: a table entry
// and a 16-byte aligned payload).
TEST(Blob, OverheadAtPaperScaleAboutOneKiB) {
  // 3 classes, 439 members, 9 observed + 14 controlled DoFs, 9 basis functions, default names.
  const auto cfg = bbip::host::load_config(bbip::host::default_config_path());
  TrainedModel m = small_model(3, 9, 14, 9);
  m.observed_names = cfg.columns.observed;
  m.controlled_names = cfg.columns.controlled;
  m.class_names = {"left_high", "middle", "right_high"};
  m.metadata = {"trainer=bbip 0.1.0", "dataset=hug_default", "config=hug_default.yaml",
                "split_seed=1", "single_class=0"};
  const int S = m.state_size();
  const int per_class[] = {146, 147, 146};
  for (int c = 0; c < 3; ++c)
    m.ensembles[static_cast<std::size_t>(c)] = Eigen::MatrixXd::Constant(per_class[c], S, 0.1);
  const Bytes bytes = m.to_blob();
  ASSERT_EQ(check(bytes), b::Status::kOk);
  std::size_t floats = 0;
  for (const auto& e : m.ensembles)
    floats += static_cast<std::size_t>(e.size());
  floats += static_cast<std::size_t>(m.basis + 1 + 3 * 5 + 81 + 4 + 9 + 9 * 2 + 3 * 2 + 3 + 81 + 1);
  const std::size_t overhead = bytes.size() - 4 * floats;
  std::printf("paper-scale blob: %zu bytes, %zu float bytes, overhead %zu bytes\n", bytes.size(),
              4 * floats, overhead);
  EXPECT_LE(overhead, 1100u);
}

TEST(Blob, ShortBuffer) {
  const Bytes bytes = small_model().to_blob();
  const Bytes cut(bytes.begin(), bytes.begin() + 63);
  EXPECT_EQ(check(cut), b::Status::kShortBuffer);
  std::vector<float> ws(4);
  b::ModelView v;
  EXPECT_EQ(b::verify(nullptr, 0, nullptr, ws.data(), ws.size(), &v), b::Status::kShortBuffer);
}

TEST(Blob, BadMagic) {
  Bytes bytes = small_model().to_blob();
  bytes[3] = 'X';
  EXPECT_EQ(check(bytes), b::Status::kBadMagic);
}

TEST(Blob, UnsupportedMajorVersion) {
  Bytes bytes = small_model().to_blob();
  put16(bytes, b::hdr::kMajor, 2);
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kUnsupportedMajor);
}

TEST(Blob, HeaderCrcMismatch) {
  Bytes bytes = small_model().to_blob();
  put32(bytes, b::hdr::kObserved, 3);
  EXPECT_EQ(check(bytes), b::Status::kHeaderCrcMismatch);
}

TEST(Blob, BadHeader) {
  Bytes bytes = small_model().to_blob();
  put32(bytes, b::hdr::kScalarType, 2);  // float64: not supported
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kBadHeader);
}

TEST(Blob, TruncatedOrTrailingBytes) {
  const Bytes bytes = small_model().to_blob();
  Bytes cut(bytes.begin(), bytes.end() - 1);
  EXPECT_EQ(check(cut), b::Status::kSizeMismatch);
  Bytes longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(check(longer), b::Status::kSizeMismatch);
}

TEST(Blob, TableOutOfBounds) {
  Bytes bytes = small_model().to_blob();
  put32(bytes, b::hdr::kSectionCount, 60);  // 60 entries do not fit
  // Only the header CRC: the table CRC cannot be computed over a table that does not fit.
  put32(bytes, b::hdr::kHeaderCrc, b::crc32(bytes.data(), b::hdr::kHeaderCrc));
  EXPECT_EQ(check(bytes), b::Status::kTableOutOfBounds);
}

TEST(Blob, TableCrcMismatch) {
  Bytes bytes = small_model().to_blob();
  bytes[64 + b::sec::kRows] ^= 1;
  EXPECT_EQ(check(bytes), b::Status::kTableCrcMismatch);
}

TEST(Blob, SectionOutOfBounds) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kBasis);
  put32(bytes, e + b::sec::kOffset, static_cast<std::uint32_t>(bytes.size()) & ~15u);
  reseal(bytes);
  b::Diagnostic diag;
  EXPECT_EQ(check(bytes, nullptr, &diag), b::Status::kSectionOutOfBounds);
  EXPECT_EQ(diag.tag, b::tag::kBasis);
}

TEST(Blob, SectionMisaligned) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kPriors);
  put32(bytes, e + b::sec::kOffset, get32(bytes, e + b::sec::kOffset) + 4);
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kSectionMisaligned);
}

TEST(Blob, SectionOverlapsTableOrAnother) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kPriors);
  put32(bytes, e + b::sec::kOffset, 64);  // on top of the table
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kSectionOverlap);
  bytes = small_model().to_blob();
  const std::size_t a = entry_of(bytes, b::tag::kBasis);
  const std::size_t c = entry_of(bytes, b::tag::kEnsemble, 0);
  put32(bytes, c + b::sec::kOffset, get32(bytes, a + b::sec::kOffset));  // on top of BASI
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kSectionOverlap);
}

TEST(Blob, SectionWrongSizeForShape) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kMeasurementNoise);
  put32(bytes, e + b::sec::kRows, 3);  // 3 x 2 floats would be 24 bytes, not 16
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kSectionWrongSize);
}

TEST(Blob, SectionCrcMismatch) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kEnsemble, 1);
  bytes[get32(bytes, e + b::sec::kOffset) + 7] ^= 0x10;  // one bit of one member
  b::Diagnostic diag;
  EXPECT_EQ(check(bytes, nullptr, &diag), b::Status::kSectionCrcMismatch);
  EXPECT_EQ(diag.tag, b::tag::kEnsemble);
  EXPECT_EQ(diag.index, 1u);
}

TEST(Blob, UnknownSections) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kMetadata);
  put32(bytes, e + b::sec::kTag, b::fourcc('Z', 'Z', 'Z', 'Z'));
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kOk);  // optional and unknown: skipped
  put16(bytes, e + b::sec::kFlags, b::kSectionMandatory);
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kUnknownMandatorySection);
}

TEST(Blob, DuplicateSection) {
  Bytes bytes = small_model().to_blob();
  const std::size_t a = entry_of(bytes, b::tag::kPriors);
  const std::size_t c = entry_of(bytes, b::tag::kProcessNoise);
  std::memcpy(bytes.data() + c, bytes.data() + a, b::kSectionEntrySize);
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kDuplicateSection);
}

TEST(Blob, MissingSection) {
  Bytes bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kLdaMean);
  put32(bytes, e + b::sec::kTag, b::fourcc('O', 'L', 'D', 'X'));
  put16(bytes, e + b::sec::kFlags, 0);
  reseal(bytes);
  b::Diagnostic diag;
  EXPECT_EQ(check(bytes, nullptr, &diag), b::Status::kMissingSection);
  EXPECT_EQ(diag.tag, b::tag::kLdaMean);
}

TEST(Blob, DimsSectionDisagreesWithHeader) {
  Bytes bytes = small_model().to_blob();
  put32(bytes, b::hdr::kMembers, 8);  // the DIMS section says 3 + 4 = 7
  reseal(bytes);
  EXPECT_EQ(check(bytes), b::Status::kInconsistentDims);
  // Or the DIMS payload itself edited (with a valid CRC): 2 basis functions per DoF.
  bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kDims);
  put32(bytes, get32(bytes, e + b::sec::kOffset) + 12, 2);
  reseal_section(bytes, e);
  EXPECT_EQ(check(bytes), b::Status::kInconsistentDims);
}

TEST(Blob, DimensionsDifferFromWhatTheFirmwareExpects) {
  const TrainedModel m = small_model();
  const Bytes bytes = m.to_blob();
  b::Expected ex;
  ex.dims = m.dims();
  ex.dims.basis = 9;
  EXPECT_EQ(check(bytes, &ex), b::Status::kDimensionMismatch);
  ex.dims = m.dims();
  const std::uint32_t members[] = {4, 3};  // same total, other split
  ex.members_per_class = members;
  EXPECT_EQ(check(bytes, &ex), b::Status::kDimensionMismatch);
}

TEST(Blob, NonFiniteValues) {
  TrainedModel m = small_model();
  m.ensembles[0](1, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check(m.to_blob()), b::Status::kNonFiniteValue);
  m = small_model();
  m.lda.coef(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(m.to_blob()), b::Status::kNonFiniteValue);
}

TEST(Blob, InvalidValues) {
  TrainedModel m = small_model();
  m.phase_priors(1, 3) = -1e-6;  // negative velocity variance
  EXPECT_EQ(check(m.to_blob()), b::Status::kInvalidValue);
  m = small_model();
  m.basis_width = 0.0;
  EXPECT_EQ(check(m.to_blob()), b::Status::kInvalidValue);
}

TEST(Blob, PriorsMustSumToOne) {
  TrainedModel m = small_model();
  m.class_priors << 0.7, 0.7;
  b::Diagnostic diag;
  EXPECT_EQ(check(m.to_blob(), nullptr, &diag), b::Status::kPriorsNotNormalised);
  EXPECT_EQ(diag.tag, b::tag::kPriors);
  m.class_priors << 1.2, -0.2;
  EXPECT_EQ(check(m.to_blob()), b::Status::kPriorsNotNormalised);
}

TEST(Blob, MeasurementNoiseMustBePositiveDefinite) {
  TrainedModel m = small_model();
  m.measurement_noise(1, 1) = -1e-5;
  EXPECT_EQ(check(m.to_blob()), b::Status::kNoiseNotPositiveDefinite);
  m = small_model();
  m.measurement_noise << 1e-5, 2e-5, 2e-5, 1e-5;  // symmetric, indefinite
  EXPECT_EQ(check(m.to_blob()), b::Status::kNoiseNotPositiveDefinite);
  m = small_model();
  m.measurement_noise(0, 1) = 5e-6;  // not symmetric
  EXPECT_EQ(check(m.to_blob()), b::Status::kNoiseNotPositiveDefinite);
  m = small_model();
  m.process_noise(1, 1) = -1e-7;
  b::Diagnostic diag;
  EXPECT_EQ(check(m.to_blob(), nullptr, &diag), b::Status::kNoiseNotPositiveDefinite);
  EXPECT_EQ(diag.tag, b::tag::kProcessNoise);
}

// ENOI (format 1.1) is optional: a model without it (what a 1.0 trainer wrote) still verifies,
// and the view says it is absent; when present it is checked like R.
TEST(Blob, EvidenceNoiseIsOptionalAndCheckedWhenPresent) {
  TrainedModel m = small_model();
  m.evidence_noise.resize(0, 0);
  Bytes bytes = m.to_blob();
  std::vector<float> ws(4);
  b::ModelView v;
  ASSERT_EQ(b::verify(bytes.data(), bytes.size(), nullptr, ws.data(), ws.size(), &v),
            b::Status::kOk);
  EXPECT_TRUE(v.evidence_noise.empty());
  EXPECT_EQ(TrainedModel::from_view(v).evidence_noise.size(), 0);
  EXPECT_EQ(get32(bytes, b::hdr::kSectionCount) + 1,
            get32(small_model().to_blob(), b::hdr::kSectionCount));

  b::Diagnostic diag;
  m = small_model();
  m.evidence_noise << 1e-8, 2e-8, 2e-8, 1e-8;  // symmetric, indefinite
  EXPECT_EQ(check(m.to_blob(), nullptr, &diag), b::Status::kNoiseNotPositiveDefinite);
  EXPECT_EQ(diag.tag, b::tag::kEvidenceNoise);
  m = small_model();
  m.evidence_noise(0, 1) = 1e-8;  // not symmetric
  EXPECT_EQ(check(m.to_blob(), nullptr, &diag), b::Status::kNoiseNotPositiveDefinite);
  EXPECT_EQ(diag.tag, b::tag::kEvidenceNoise);
  bytes = small_model().to_blob();
  const std::size_t e = entry_of(bytes, b::tag::kEvidenceNoise);
  put32(bytes, e + b::sec::kRows, 1);  // 1 x 4: the same 16 bytes, not Do x Do
  put32(bytes, e + b::sec::kCols, 4);
  reseal(bytes);
  EXPECT_EQ(check(bytes, nullptr, &diag), b::Status::kInconsistentDims);
  EXPECT_EQ(diag.tag, b::tag::kEvidenceNoise);
  m = small_model();
  m.evidence_noise(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(m.to_blob(), nullptr, &diag), b::Status::kNonFiniteValue);
  EXPECT_EQ(diag.tag, b::tag::kEvidenceNoise);
}

TEST(Blob, WorkspaceTooSmall) {
  const Bytes bytes = small_model().to_blob();
  EXPECT_EQ(check(bytes, nullptr, nullptr, 3), b::Status::kWorkspaceTooSmall);
}

TEST(Blob, StatusTextsFollowTheEnumOrder) {
  EXPECT_STREQ(b::status_name(b::Status::kOk), "ok");
  EXPECT_STREQ(b::status_name(b::Status::kSizeMismatch), "size_mismatch");
  EXPECT_STREQ(b::status_name(b::Status::kSectionCrcMismatch), "section_crc_mismatch");
  EXPECT_STREQ(b::status_name(b::Status::kDimensionMismatch), "dimension_mismatch");
  EXPECT_STREQ(b::status_name(b::Status::kWorkspaceTooSmall), "workspace_too_small");
  EXPECT_STREQ(b::status_name(static_cast<b::Status>(200)), "unknown_status");
}

TEST(Blob, EveryStatusHasANameAndMessage) {
  for (int s = 0; s <= static_cast<int>(b::Status::kWorkspaceTooSmall); ++s) {
    EXPECT_STRNE(b::status_name(static_cast<b::Status>(s)), "unknown_status");
    EXPECT_GT(std::strlen(b::status_message(static_cast<b::Status>(s))), 5u);
  }
}

TEST(Blob, EveryFlippedBitAndEveryTruncationIsRefused) {
  // The CRCs cover the header, the table and every payload, and the padding between them must be
  // zero (non_zero_padding): every single flipped bit anywhere is caught, and so is every cut.
  const Bytes good = small_model().to_blob();
  ASSERT_EQ(check(good), b::Status::kOk);
  std::size_t padding = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad[i] ^= static_cast<std::uint8_t>(1u << bit);
      const b::Status s = check(bad);
      EXPECT_NE(s, b::Status::kOk) << "byte " << i << " bit " << bit;
      if (s == b::Status::kNonZeroPadding) ++padding;
    }
  }
  EXPECT_GT(padding, 0u) << "the model has padding, and a flip there is what the check is for";
  for (std::size_t n = 0; n < good.size(); ++n) {
    const Bytes cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_NE(check(cut), b::Status::kOk) << "cut to " << n << " bytes";
  }
}

// The default blob (446 KB): every truncation, and every bit of every byte that is no section's
// payload (header, table, padding: where a CRC-32 over the payload does not already catch any
// single flipped bit by construction) and of every 997th payload byte. BBIP_BLOB_EVERY_BIT=1
// flips every bit of every byte instead (3.6 M verifications, about an hour here).
TEST(Blob, DefaultBlobRefusesEveryCutAndFlippedBit) {
  const Bytes good = read_file(std::string(BBIP_SOURCE_DIR) + "/codegen/models/hug_default.blob");
  ASSERT_EQ(check(good), b::Status::kOk);
  std::vector<bool> in_payload(good.size(), false);
  for (std::uint32_t i = 0; i < get32(good, b::hdr::kSectionCount); ++i) {
    const std::size_t e = get32(good, b::hdr::kTableOffset) + i * 32;
    const std::uint32_t off = get32(good, e + b::sec::kOffset);
    for (std::uint32_t k = 0; k < get32(good, e + b::sec::kSize); ++k)
      in_payload[off + k] = true;
  }
  const char* every = std::getenv("BBIP_BLOB_EVERY_BIT");
  const bool all = every != nullptr && std::string(every) == "1";
  std::size_t flips = 0, payload_bytes = 0;
  Bytes bad = good;
  for (std::size_t i = 0; i < good.size(); ++i) {
    if (in_payload[i]) ++payload_bytes;
    if (!all && in_payload[i] && payload_bytes % 997 != 0) continue;
    for (int bit = 0; bit < 8; ++bit) {
      bad[i] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_NE(check(bad), b::Status::kOk) << "byte " << i << " bit " << bit;
      bad[i] = good[i];
      ++flips;
    }
  }
  std::size_t cuts = 0;
  std::vector<float> ws(1024);
  b::ModelView view;
  for (std::size_t n = 0; n < good.size(); ++n, ++cuts) {  // in place: the first n bytes
    EXPECT_NE(b::verify(good.data(), n, nullptr, ws.data(), ws.size(), &view), b::Status::kOk) << n;
  }
  std::printf("%zu flipped bits and %zu cuts of the %zu-byte default blob refused\n", flips, cuts,
              good.size());
}

}  // namespace
