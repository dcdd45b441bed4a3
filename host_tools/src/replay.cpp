// The models compiled into the host tools, and the replay CSV writer.
#include "bbip/host/replay.hpp"

#include <cstdio>
#include <fstream>

#include "bbip/host/model.hpp"
#include "bbip/host/replay_engine.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "bbip/model/hug_default_bip/model_dims.hpp"
#include "replay_models.hpp"

namespace bbip::host {

std::vector<std::string> compiled_models() {
  std::vector<std::string> out = {describe<model::hug_default::Dims>("hug_default"),
                                  describe<model::hug_default_bip::Dims>("hug_default_bip")};
  for (auto& m : extra_models())
    out.push_back(std::move(m));
  return out;
}

namespace {

bool find_engine(const blob::ModelView& v, const std::vector<std::uint8_t>& blob,
                 const fw::FilterConfig& config, std::unique_ptr<ReplayEngine>* out) {
  return try_engine<model::hug_default::Dims>("hug_default", v, blob, config, out) ||
         try_engine<model::hug_default_bip::Dims>("hug_default_bip", v, blob, config, out) ||
         try_extra_engines(v, blob, config, out);
}

}  // namespace

bool has_replay_engine(const std::vector<std::uint8_t>& blob) {
  return find_engine(verify_or_throw(blob, "model"), blob, fw::FilterConfig{}, nullptr);
}

std::unique_ptr<ReplayEngine> find_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::FilterConfig& config) {
  std::unique_ptr<ReplayEngine> e;
  find_engine(verify_or_throw(blob, "model"), blob, config, &e);
  return e;
}

std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::FilterConfig& config) {
  const blob::ModelView v = verify_or_throw(blob, "model");
  std::unique_ptr<ReplayEngine> e;
  if (find_engine(v, blob, config, &e)) return e;
  const blob::Dims& d = v.dims;
  std::string list;
  for (const auto& m : compiled_models())
    list += "\n  " + m;
  throw std::runtime_error("no firmware build for this model's dimensions (" +
                           std::to_string(d.classes) + " classes, " + std::to_string(d.members) +
                           " members, " + std::to_string(d.observed) + "+" +
                           std::to_string(d.controlled) + " DoFs); compiled in:" + list +
                           "\nbuild one with bbip_add_model() (codegen/BbipModel.cmake) or "
                           "-DBBIP_EXTRA_MODELS=<blob> (bbip eval does this itself)");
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

ReplayResult read_replay_csv(const std::string& path, int controlled, int classes) {
  const CsvTable t = read_csv(path);
  const Eigen::Index width = Eigen::Index{5} + controlled + classes;  // t, Dc, 3 phase, C, status
  if (t.values.cols() != width) {
    throw DataError(path, 1, 0,
                    "a replay file for " + std::to_string(controlled) + " controlled DoFs and " +
                        std::to_string(classes) + " classes has " + std::to_string(width) +
                        " columns, this one " + std::to_string(t.values.cols()));
  }
  ReplayResult r;
  for (Eigen::Index k = 0; k < t.values.rows(); ++k) {
    ReplayRow row;
    row.t = t.values(k, 0);
    for (int j = 0; j < controlled; ++j)
      row.controlled.push_back(t.values(k, 1 + j));
    row.phase = t.values(k, 1 + controlled);
    row.phase_velocity = t.values(k, 2 + controlled);
    row.phase_spread = t.values(k, 3 + controlled);
    for (int c = 0; c < classes; ++c)
      row.class_probability.push_back(t.values(k, 4 + controlled + c));
    row.status = static_cast<fw::TickStatus>(static_cast<int>(t.values(k, width - 1)));
    r.rows.push_back(std::move(row));
  }
  return r;
}

}  // namespace bbip::host
