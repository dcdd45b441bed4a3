// The models compiled into the host tools, and the replay CSV writer.
#include "bbip/host/replay.hpp"

#include <cstdio>
#include <fstream>

#include "bbip/host/model.hpp"
#include "bbip/host/replay_engine.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "bbip/model/hug_default_bip/model_dims.hpp"

namespace bbip::host {
namespace {

template <typename Dims>
bool dims_match(const blob::Dims& d, const blob::ModelView& v) {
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

}  // namespace

std::vector<std::string> compiled_models() {
  return {describe<model::hug_default::Dims>("hug_default"),
          describe<model::hug_default_bip::Dims>("hug_default_bip")};
}

std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::FilterConfig& config) {
  const blob::ModelView v = verify_or_throw(blob, "model");
  const blob::Dims& d = v.dims;
  if (dims_match<model::hug_default::Dims>(d, v)) {
    return std::make_unique<FirmwareReplay<model::hug_default::Dims>>("hug_default", blob, config);
  }
  if (dims_match<model::hug_default_bip::Dims>(d, v)) {
    return std::make_unique<FirmwareReplay<model::hug_default_bip::Dims>>("hug_default_bip", blob,
                                                                          config);
  }
  std::string list;
  for (const auto& m : compiled_models())
    list += "\n  " + m;
  throw std::runtime_error("no firmware build for this model's dimensions (" +
                           std::to_string(d.classes) + " classes, " + std::to_string(d.members) +
                           " members, " + std::to_string(d.observed) + "+" +
                           std::to_string(d.controlled) + " DoFs); compiled in:" + list +
                           "\nbuild one with bbip_add_model() (codegen/BbipModel.cmake)");
}

void write_replay_csv(const std::string& path, const ReplayEngine& engine, const ReplayResult& r) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create");
  out << "t";
  for (const auto& n : engine.controlled_names())
    out << "," << n;
  out << ",phase,phase_velocity,phase_spread";
  for (const auto& n : engine.class_names())
    out << ",p_" << n;
  out << ",status\n";
  char buf[64];
  for (const auto& row : r.rows) {
    std::snprintf(buf, sizeof buf, "%.6f", row.t);
    out << buf;
    // %.9g round-trips a float exactly: the file is a bit-exact record of the firmware output.
    for (double v : row.controlled) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    for (double v : {row.phase, row.phase_velocity, row.phase_spread}) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    for (double v : row.class_probability) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      out << buf;
    }
    out << "," << static_cast<int>(row.status) << "\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace bbip::host
