// The bbip model blob: the one definition of the wire format, shared by the host writer and the
// firmware verifier. FORMAT.md beside this folder documents it byte by byte.
//
// Everything is little-endian; every multi-byte field is read and written with memcpy (no
// unaligned or type-punned loads). Firmware-safe: no heap, no exceptions, constexpr tables.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace bbip::blob {

static_assert(std::endian::native == std::endian::little,
              "the blob is little-endian and read in place; add byte swapping for BE targets");

inline constexpr std::uint8_t kMagic[8] = {'B', 'B', 'I', 'P', 'M', 'D', 'L', 0};
inline constexpr std::uint16_t kVersionMajor = 1;  // incompatible layout changes
inline constexpr std::uint16_t kVersionMinor = 3;  // compatible additions (new optional sections)
inline constexpr std::uint32_t kHeaderSize = 64;
inline constexpr std::uint32_t kSectionEntrySize = 32;
inline constexpr std::uint32_t kAlignment = 16;  // every section's offset
inline constexpr std::uint32_t kMaxSections = 64;

enum class ScalarType : std::uint32_t { kFloat32 = 1 };

// Element type of a section's payload.
enum class ElementType : std::uint16_t {
  kFloat32 = 1,  // IEEE 754 binary32, rows x cols, row-major
  kUint32 = 2,   // rows x cols, row-major
  kStrings = 3,  // `rows` NUL-terminated UTF-8 strings back to back (cols = 0)
};

inline constexpr std::uint16_t kSectionMandatory = 1u << 0;

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24;
}

// Section tags. `index` distinguishes per-class sections.
namespace tag {
inline constexpr std::uint32_t kDims = fourcc('D', 'I', 'M', 'S');      // u32 1 x (5 + C)
inline constexpr std::uint32_t kNames = fourcc('N', 'A', 'M', 'E');     // strings: C + Do + Dc
inline constexpr std::uint32_t kBasis = fourcc('B', 'A', 'S', 'I');     // f32 1 x (B + 1)
inline constexpr std::uint32_t kEnsemble = fourcc('E', 'N', 'S', 'M');  // f32 E_c x S, index c
inline constexpr std::uint32_t kPriors = fourcc('P', 'R', 'I', 'O');    // f32 C x 5
inline constexpr std::uint32_t kMeasurementNoise = fourcc('M', 'N', 'O', 'I');  // f32 Do x Do
inline constexpr std::uint32_t kProcessNoise = fourcc('P', 'N', 'O', 'I');      // f32 2 x 2
inline constexpr std::uint32_t kLdaMean = fourcc('L', 'D', 'A', 'X');           // f32 1 x Do
inline constexpr std::uint32_t kLdaProjection = fourcc('L', 'D', 'A', 'W');     // f32 Do x k
inline constexpr std::uint32_t kLdaCoef = fourcc('L', 'D', 'A', 'B');           // f32 C x k
inline constexpr std::uint32_t kLdaIntercept = fourcc('L', 'D', 'A', '0');      // f32 1 x C
inline constexpr std::uint32_t kMetadata = fourcc('M', 'E', 'T', 'A');  // strings (optional)
// Since 1.1 (optional): per-frame noise of the class evidence, f32 Do x Do.
inline constexpr std::uint32_t kEvidenceNoise = fourcc('E', 'N', 'O', 'I');
// Since 1.2 (optional): the tick rate in Hz the phase velocities are per tick of, f32 1 x 1.
inline constexpr std::uint32_t kTickRate = fourcc('T', 'I', 'C', 'K');
// Since 1.3 (optional, all four or none; KEEP optional with them): the safety model of the gate
// (firmware/include/bbip/fw/safety_gate.hpp), layouts in namespace safety below.
inline constexpr std::uint32_t kRobotJoints = fourcc('R', 'O', 'B', 'O');     // f32 Dc x 20
inline constexpr std::uint32_t kCapsules = fourcc('C', 'A', 'P', 'S');        // f32 N x 9
inline constexpr std::uint32_t kCollisionPairs = fourcc('C', 'P', 'A', 'I');  // u32 P x 2
inline constexpr std::uint32_t kSafetyParams = fourcc('S', 'A', 'F', 'E');    // f32 1 x 3
inline constexpr std::uint32_t kKeepout = fourcc('K', 'E', 'E', 'P');         // u32 1 x 3
}  // namespace tag

// The columns of the safety sections (format 1.3).
namespace safety {
// ROBO: one row per controlled DoF, in the model's order; each a revolute joint. The joints of a
// chain are consecutive rows, in chain order from its root; every chain hangs off one common
// root frame (the robot's base, the frame of the observations). Link frame k + 1 of a chain =
// link frame k * [R | p] * Rot(axis, q), link frame 0 = the root.
inline constexpr int kJointChain = 0;      // chain index: 0 for the first row, then +0 or +1
inline constexpr int kJointRotation = 1;   // 9: R, row-major
inline constexpr int kJointPosition = 10;  // 3: p (m)
inline constexpr int kJointAxis = 13;      // 3: unit axis in the joint frame
inline constexpr int kJointLower = 16;     // position limits (rad)
inline constexpr int kJointUpper = 17;
inline constexpr int kJointVelocity = 18;      // |velocity| limit (rad/s)
inline constexpr int kJointAcceleration = 19;  // |acceleration| limit (rad/s^2)
inline constexpr int kJointColumns = 20;
// CAPS: one row per capsule, its segment end points in its link's frame.
inline constexpr int kCapsuleChain = 0;  // 0 when link is 0 (the common root)
inline constexpr int kCapsuleLink =
    1;                               // 0 = the root, k = the child link of the chain's k-th joint
inline constexpr int kCapsuleA = 2;  // 3
inline constexpr int kCapsuleB = 5;  // 3
inline constexpr int kCapsuleRadius = 8;
inline constexpr int kCapsuleColumns = 9;
// CPAI: the pairs the gate checks, [i, j] with i < j <= N; j == N is the keep-out sphere (KEEP).
// SAFE:
inline constexpr int kMargin = 0;         // clearance every checked pair keeps (m)
inline constexpr int kKeepoutRadius = 1;  // the keep-out sphere around the person's head (m)
inline constexpr int kGjkIterations = 2;  // libccd's iteration bound per pair (an integer)
inline constexpr int kParamColumns = 3;
// KEEP: the observed DoFs (indices) that are the keep-out sphere's centre x, y, z.
inline constexpr std::uint32_t kMaxChains = 4;
inline constexpr std::uint32_t kMaxCapsules = 64;
inline constexpr std::uint32_t kMaxPairs = 1024;
inline constexpr std::uint32_t kMaxGjkIterations = 1000;
}  // namespace safety

// The tick rate of a blob without TICK (formats 1.0 and 1.1 were trained for 120 Hz).
inline constexpr float kDefaultTickRateHz = 120.0f;
inline constexpr float kMaxTickRateHz = 10000.0f;

// Byte offsets of the header fields.
namespace hdr {
inline constexpr std::size_t kMagic = 0;          // u8[8]
inline constexpr std::size_t kMajor = 8;          // u16
inline constexpr std::size_t kMinor = 10;         // u16
inline constexpr std::size_t kHeaderSize = 12;    // u32 = 64
inline constexpr std::size_t kTotalSize = 16;     // u32, the whole blob
inline constexpr std::size_t kScalarType = 20;    // u32 ScalarType
inline constexpr std::size_t kNumClasses = 24;    // u32 C
inline constexpr std::size_t kObserved = 28;      // u32 Do
inline constexpr std::size_t kControlled = 32;    // u32 Dc
inline constexpr std::size_t kBasis = 36;         // u32 B (per DoF)
inline constexpr std::size_t kMembers = 40;       // u32 E = sum of E_c
inline constexpr std::size_t kLdaRank = 44;       // u32 k
inline constexpr std::size_t kSectionCount = 48;  // u32
inline constexpr std::size_t kTableOffset = 52;   // u32
inline constexpr std::size_t kTableCrc = 56;      // u32 CRC-32 of the section table = model id
inline constexpr std::size_t kHeaderCrc = 60;     // u32 CRC-32 of bytes [0, 60)
}  // namespace hdr

// Byte offsets inside one 32-byte section table entry.
namespace sec {
inline constexpr std::size_t kTag = 0;     // u32 fourcc
inline constexpr std::size_t kType = 4;    // u16 ElementType
inline constexpr std::size_t kFlags = 6;   // u16 kSectionMandatory | ...
inline constexpr std::size_t kOffset = 8;  // u32 from the start of the blob, 16-aligned
inline constexpr std::size_t kSize = 12;   // u32 payload bytes
inline constexpr std::size_t kRows = 16;   // u32
inline constexpr std::size_t kCols = 20;   // u32
inline constexpr std::size_t kIndex = 24;  // u32 class index for per-class sections, else 0
inline constexpr std::size_t kCrc = 28;    // u32 CRC-32 of the payload
}  // namespace sec

// One ensemble member's state, a row of an ENSM section and a member of the filter:
// [phase, phase velocity, weights], the weights DoF-major (DoF d's B basis weights together;
// the observed DoFs first, then the controlled ones). The trainer, the filter and the generated
// dimensions read the layout from here and nowhere else.
namespace state {
inline constexpr int kPhase = 0;
inline constexpr int kPhaseVelocity = 1;
inline constexpr int kWeights = 2;  // the first weight
// The state size for `dofs` DoFs of `basis` weights each (int in the firmware, u32 in the blob).
template <typename Int>
constexpr Int size(Int dofs, Int basis) {
  return static_cast<Int>(kWeights) + dofs * basis;
}
// The index of DoF `dof`'s weight of basis function `b`.
template <typename Int>
constexpr Int weight(Int dof, Int b, Int basis) {
  return static_cast<Int>(kWeights) + dof * basis + b;
}
}  // namespace state

// The columns of the PRIO section, one row per class.
namespace prior {
inline constexpr int kClass = 0;             // the class prior pi_c
inline constexpr int kPhaseMean = 1;         // the phase prior's mean
inline constexpr int kPhaseVariance = 2;     // and variance
inline constexpr int kVelocityMean = 3;      // the phase velocity's mean (per tick)
inline constexpr int kVelocityVariance = 4;  // and variance
inline constexpr int kColumns = 5;
}  // namespace prior

// CRC-32/ISO-HDLC (the zlib/PNG CRC): reflected polynomial 0xEDB88320, init and xorout
// 0xFFFFFFFF. check("123456789") = 0xCBF43926.
namespace detail {
struct CrcTable {
  std::uint32_t v[256];
};
constexpr CrcTable make_crc_table() {
  CrcTable t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k)
      c = ((c & 1u) != 0u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t.v[i] = c;
  }
  return t;
}
inline constexpr CrcTable kCrcTable = make_crc_table();
}  // namespace detail

constexpr std::uint32_t crc32_update(std::uint32_t state, const std::uint8_t* data,
                                     std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    state = detail::kCrcTable.v[(state ^ data[i]) & 0xFFu] ^ (state >> 8);
  }
  return state;
}

constexpr std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  return crc32_update(0xFFFFFFFFu, data, size) ^ 0xFFFFFFFFu;
}

}  // namespace bbip::blob
