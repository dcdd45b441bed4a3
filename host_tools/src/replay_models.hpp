// Private to the replay harness: matching a blob to a compiled-in firmware build.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bbip/host/model.hpp"
#include "bbip/host/replay_engine.hpp"

namespace bbip::host {

template <typename Dims>
bool dims_match(const blob::ModelView& v) {
  const blob::Dims& d = v.dims;
  if (d.classes != static_cast<std::uint32_t>(Dims::kClasses) ||
      d.observed != static_cast<std::uint32_t>(Dims::kObserved) ||
      d.controlled != static_cast<std::uint32_t>(Dims::kControlled) ||
      d.basis != static_cast<std::uint32_t>(Dims::kBasis) ||
      d.lda_rank != static_cast<std::uint32_t>(Dims::kLdaRank) ||
      d.members != static_cast<std::uint32_t>(Dims::kMembers)) {
    return false;
  }
  for (int c = 0; c < Dims::kClasses; ++c) {
    if (v.members_per_class[c] !=
        static_cast<std::uint32_t>(Dims::kMembersPerClass[static_cast<std::size_t>(c)])) {
      return false;
    }
  }
  return true;
}

template <typename Dims>
std::string describe(const char* name) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s (%d classes, %d members, %d+%d DoFs, %d basis)", name,
                Dims::kClasses, Dims::kMembers, Dims::kObserved, Dims::kControlled, Dims::kBasis);
  return buf;
}

// Whether the compiled-in build for Dims fits the verified model `v`; if it does and `out` is not
// null, the engine is made into *out (the blob is verified once, by the caller).
template <typename Dims>
bool try_engine(const char* name, const blob::ModelView& v, const std::vector<std::uint8_t>& blob,
                const fw::FilterConfig& config, std::unique_ptr<ReplayEngine>* out) {
  if (!dims_match<Dims>(v)) return false;
  if (out != nullptr) *out = std::make_unique<FirmwareReplay<Dims>>(name, blob, config);
  return true;
}

// From the generated extra_models.cpp (BBIP_EXTRA_MODELS): try_engine over the extra builds.
bool try_extra_engines(const blob::ModelView& v, const std::vector<std::uint8_t>& blob,
                       const fw::FilterConfig& config, std::unique_ptr<ReplayEngine>* out);
std::vector<std::string> extra_models();

}  // namespace bbip::host
