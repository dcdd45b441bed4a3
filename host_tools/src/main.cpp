// bbip: the host command. Subcommands:
//   synth   write the simulated hug dataset
//   data    read a dataset through the reader (validates every file) and print its summary
//   train   learn a B-BIP model (or plain BIP with --single-class) and write the blob
//   inspect print a blob's header, dimensions and sections, and verify it
//   codegen generate model_dims.hpp and model_data.cpp from a blob
//   replay  run the firmware's controller over recorded demos at the model's tick rate
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>

#include "bbip/blob/verify.hpp"
#include "bbip/blob/writer.hpp"
#include "bbip/codegen/codegen.hpp"
#include "bbip/host/bus_tools.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/eval.hpp"
#include "bbip/host/filter_options.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/host/replay_command.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/train.hpp"
#include "bbip/host/tune.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

using namespace bbip::host;

int run_synth(const SynthOptions& opt, const std::string& config_path) {
  const Config cfg =
      load_config(config_path.empty() ? default_config_path() : std::filesystem::path(config_path));
  const RobotDescription robot = robot_of(cfg);
  std::printf(
      "bbip synth: writing %d classes x %d %speople x %d demos + 2 x %d switching demos to %s\n", 3,
      opt.participants, opt.population == Population::kHeldOut ? "held-out " : "",
      opt.demos_per_class, opt.switching_demos, opt.out.c_str());
  const SynthResult r = synthesize(opt, robot);
  std::map<std::string, int> per_label;
  double dmin = 1e9, dmax = 0, clear = 1e9, speed = 0;
  long frames = 0;
  int glitches = 0;
  for (const auto& d : r.demos) {
    ++per_label[d.label];
    dmin = std::min(dmin, d.duration_s);
    dmax = std::max(dmax, d.duration_s);
    clear = std::min(clear, d.min_arm_clearance_m);
    speed = std::max(speed, d.max_speed_ratio);
    frames += std::lround(d.duration_s * opt.rate_hz) + 1;
    if (!d.glitch.empty()) ++glitches;
  }
  for (const auto& [label, n] : per_label)
    std::printf("  %-28s %4d demos\n", label.c_str(), n);
  std::printf("  %zu demos, %ld frames at %.0f Hz, durations %.2f-%.2f s\n", r.demos.size(), frames,
              opt.rate_hz, dmin, dmax);
  std::printf("  marker glitches injected: %d (listed in synth_truth.csv)\n", glitches);
  std::printf("  min arm-arm capsule clearance %.3f m; peak joint speed %.0f%% of the URDF limit\n",
              clear, 100.0 * speed);
  std::printf("  done in %.2f s\n", r.seconds);
  return 0;
}

int run_data(const std::string& dir, const std::string& config_path) {
  const Config cfg =
      load_config(config_path.empty() ? default_config_path() : std::filesystem::path(config_path));
  const Dataset ds = read_dataset(dir, cfg.columns);
  std::printf("dataset %s: %zu observed, %zu controlled DoFs\n", dir.c_str(),
              cfg.columns.observed.size(), cfg.columns.controlled.size());
  auto report = [](const std::string& label, const std::vector<const Demo*>& demos) {
    std::size_t fmin = SIZE_MAX, fmax = 0, total = 0;
    for (const auto* d : demos) {
      fmin = std::min(fmin, d->frames());
      fmax = std::max(fmax, d->frames());
      total += d->frames();
    }
    std::printf("  %-28s %4zu demos, %7zu frames (%zu-%zu per demo)\n", label.c_str(), demos.size(),
                total, fmin, fmax);
  };
  for (const auto& c : ds.classes)
    report(c, ds.demos_of(c));
  for (const auto& t : ds.transitions) {
    std::vector<const Demo*> v;
    for (const auto& d : ds.switching) {
      if (d.label == t) v.push_back(&d);
    }
    report("switching/" + t, v);
  }
  return 0;
}

int run_train(const std::string& data_dir, const std::string& config_path, const std::string& out,
              bool single_class) {
  const Config cfg =
      load_config(config_path.empty() ? default_config_path() : std::filesystem::path(config_path));
  std::printf("bbip train: reading %s (config %s)\n", data_dir.c_str(), cfg.path.c_str());
  const Dataset ds = read_dataset(data_dir, cfg.columns, false);
  TrainOptions opt;
  opt.single_class = single_class;
  TrainReport rep;
  const TrainedModel model = train(ds, cfg, opt, &rep);
  const auto bytes = model.to_blob();
  const auto view = verify_or_throw(bytes, "trained model");
  write_file_bytes(out, bytes);
  const auto manifest = split_manifest_path(out);
  write_split_manifest(manifest, data_dir, cfg, opt, rep, view.model_id);
  std::size_t dropped = 0, ntrain = 0, nval = 0;
  std::printf("  %zu demos read in %zu classes\n", rep.demos_read, ds.classes.size());
  for (const auto& [cls, s] : rep.split) {
    std::printf("  %-24s train %4zu  validation %4zu  dropped as outliers %3zu\n", cls.c_str(),
                s.train.size(), s.validation.size(), s.dropped.size());
    dropped += s.dropped.size();
    ntrain += s.train.size();
    nval += s.validation.size();
  }
  std::printf("  total: train %zu, validation %zu, dropped %zu (%.1f sigma rule)\n", ntrain, nval,
              dropped, cfg.train.outlier_sigma);
  for (const auto& [cls, s] : rep.split) {
    for (std::size_t i = 0; i < s.dropped.size() && i < s.dropped_why.size(); ++i) {
      const auto& w = s.dropped_why[i];
      std::printf("  dropped %s: %s %.1f sd from its class at time %.2f (threshold %.2f)\n",
                  s.dropped[i].c_str(), rep.dof_names[static_cast<std::size_t>(w.dof)].c_str(),
                  w.sd, w.phase, w.threshold);
    }
  }
  std::printf("  basis fit RMS residual per DoF:");
  for (Eigen::Index d = 0; d < rep.fit_rms.size(); ++d) {
    std::printf("%s %s %.2g", d % 6 == 0 ? "\n   " : "",
                rep.dof_names[static_cast<std::size_t>(d)].c_str(), rep.fit_rms(d));
  }
  std::printf("\n  model %08x: %u classes, %u members, state %u, LDA rank %u, blob %zu bytes\n",
              view.model_id, view.dims.classes, view.dims.members, view.dims.state(),
              view.dims.lda_rank, bytes.size());
  if (!model.safety.empty()) {
    const SafetyModel& sm = model.safety;
    std::printf(
        "  safety model: %d capsules, %d pairs checked (left out: %d on one body or "
        "neighbouring links, %d within the margin at the zero pose)%s\n",
        sm.capsule_count(), sm.pair_count(), sm.adjacent_pairs, sm.zero_pose_pairs,
        sm.keepout.empty() ? "" : ", with the head keep-out");
    std::vector<const Demo*> all;
    for (const auto* list : {&ds.demos, &ds.switching}) {
      for (const auto& d : *list)
        all.push_back(&d);
    }
    const SafetyAudit audit = audit_demonstrations(bytes, all);
    std::printf(
        "  safety model against the demonstrated robot: %d of %d demos (%d of %d frames) "
        "come within a margin%s\n",
        audit.demos_within, audit.demos, audit.frames_within, audit.frames,
        audit.demos_within > 0 ? "; the gate would stop them there:" : "");
    auto name = [&](int i) {
      return i == sm.capsule_count() ? std::string("keep-out")
                                     : sm.capsule_links[static_cast<std::size_t>(i)];
    };
    for (std::size_t i = 0; i < audit.pairs.size() && i < 6; ++i) {
      const PairAudit& p = audit.pairs[i];
      std::printf("    %s vs %s: %d frames in %d demos, clearance down to %.3f m\n",
                  name(p.first).c_str(), name(p.second).c_str(), p.frames, p.demos,
                  p.min_clearance_m);
    }
  } else {
    std::printf("  safety model: none (the config has no 'safety' section)\n");
  }
  std::printf("  wrote %s and %s in %.2f s\n", out.c_str(), manifest.c_str(), rep.seconds);
  return 0;
}

int run_inspect(const std::string& path) {
  namespace b = bbip::blob;
  const auto bytes = read_file_bytes(path);
  auto u16 = [&](std::size_t at) {
    std::uint16_t v = 0;
    if (at + 2 <= bytes.size()) std::memcpy(&v, bytes.data() + at, 2);
    return v;
  };
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    if (at + 4 <= bytes.size()) std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  std::printf("%s: %zu bytes\n", path.c_str(), bytes.size());
  b::Dims dims;
  b::Status st = b::peek_dims(bytes.data(), bytes.size(), &dims);
  if (st == b::Status::kOk) {
    std::printf("  format %u.%u, total size %u, scalar type %u\n", u16(b::hdr::kMajor),
                u16(b::hdr::kMinor), u32(b::hdr::kTotalSize), u32(b::hdr::kScalarType));
    std::printf(
        "  classes %u, observed %u, controlled %u, basis %u, members %u, LDA rank %u, "
        "state %u\n",
        dims.classes, dims.observed, dims.controlled, dims.basis, dims.members, dims.lda_rank,
        dims.state());
    const std::uint32_t n = u32(b::hdr::kSectionCount), table = u32(b::hdr::kTableOffset);
    if (n <= b::kMaxSections &&
        static_cast<std::uint64_t>(table) + static_cast<std::uint64_t>(n) * b::kSectionEntrySize <=
            bytes.size()) {
      std::printf("  %-4s %5s %4s %4s %8s %8s %10s %8s\n", "tag", "index", "type", "flag", "offset",
                  "size", "shape", "crc");
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::size_t e = table + i * b::kSectionEntrySize;
        char shape[32];
        std::snprintf(shape, sizeof shape, "%ux%u", u32(e + b::sec::kRows), u32(e + b::sec::kCols));
        std::printf("  %-4s %5u %4u %4u %8u %8u %10s %08x\n", b::tag_text(u32(e)).c_str(),
                    u32(e + b::sec::kIndex), u16(e + b::sec::kType), u16(e + b::sec::kFlags),
                    u32(e + b::sec::kOffset), u32(e + b::sec::kSize), shape, u32(e + b::sec::kCrc));
      }
    }
  }
  b::ModelView view;
  b::Diagnostic diag;
  if (st == b::Status::kOk) st = b::verify_bytes(bytes, &view, &diag);
  if (st != b::Status::kOk) {
    std::printf("  verification FAILED: %s\n", b::error_text(st, diag).c_str());
    return 1;
  }
  std::printf("  classes:");
  for (std::uint32_t c = 0; c < view.dims.classes; ++c) {
    std::printf(" %s (%u members, prior %.3f)", view.class_names.at(c), view.members_per_class[c],
                static_cast<double>(view.priors(c, bbip::blob::prior::kClass)));
  }
  std::printf("\n  observed:");
  for (std::uint32_t i = 0; i < view.dims.observed; ++i)
    std::printf(" %s", view.dof_names.at(i));
  std::printf("\n  controlled:");
  for (std::uint32_t i = view.dims.observed; i < view.dims.dofs(); ++i)
    std::printf(" %s", view.dof_names.at(i));
  std::printf("\n  tick rate: %g Hz (the phase velocities are per tick)\n",
              static_cast<double>(view.tick_rate_hz));
  if (view.has_safety()) {
    namespace s = bbip::blob::safety;
    const auto& J = view.robot_joints;
    const auto& C = view.capsules;
    const auto& P = view.safety_params;
    std::printf(
        "  safety model: %u capsules, %u pairs checked, margin %.3f m, GJK at most %g "
        "iterations per pair",
        C.rows(), view.collision_pairs.rows(), static_cast<double>(P[s::kMargin]),
        static_cast<double>(P[s::kGjkIterations]));
    if (!view.keepout_dofs.empty()) {
      std::printf("; keep-out sphere %.3f m around %s, %s, %s",
                  static_cast<double>(P[s::kKeepoutRadius]),
                  view.dof_names.at(view.keepout_dofs[0]), view.dof_names.at(view.keepout_dofs[1]),
                  view.dof_names.at(view.keepout_dofs[2]));
    }
    std::printf("\n    %-10s %5s %8s %8s %9s %10s\n", "joint", "chain", "lower", "upper",
                "vel rad/s", "acc rad/s2");
    for (std::uint32_t j = 0; j < J.rows(); ++j) {
      std::printf(
          "    %-10s %5g %8.3f %8.3f %9.2f %10.2f\n", view.dof_names.at(view.dims.observed + j),
          static_cast<double>(J(j, s::kJointChain)), static_cast<double>(J(j, s::kJointLower)),
          static_cast<double>(J(j, s::kJointUpper)), static_cast<double>(J(j, s::kJointVelocity)),
          static_cast<double>(J(j, s::kJointAcceleration)));
    }
    std::printf("    capsules (chain, link: radius, length):");
    for (std::uint32_t i = 0; i < C.rows(); ++i) {
      const double dx = static_cast<double>(C(i, s::kCapsuleB) - C(i, s::kCapsuleA));
      const double dy = static_cast<double>(C(i, s::kCapsuleB + 1) - C(i, s::kCapsuleA + 1));
      const double dz = static_cast<double>(C(i, s::kCapsuleB + 2) - C(i, s::kCapsuleA + 2));
      std::printf(
          "%s %u: %g,%g: %.3f, %.3f", i % 4 == 0 ? "\n     " : "", i,
          static_cast<double>(C(i, s::kCapsuleChain)), static_cast<double>(C(i, s::kCapsuleLink)),
          static_cast<double>(C(i, s::kCapsuleRadius)), std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    std::printf("\n");
  } else {
    std::printf("  safety model: none (the gate passes this model's predictions through)\n");
  }
  for (std::uint32_t i = 0; i < view.metadata.count(); ++i)
    std::printf("  %s\n", view.metadata.at(i));
  std::printf("  verification: ok, model id %08x\n", view.model_id);
  return 0;
}

int run_codegen(const std::string& blob, const std::string& out, const std::string& name) {
  const auto bytes = read_file_bytes(blob);
  const auto g =
      bbip::codegen::generate(bytes, name, std::filesystem::path(blob).filename().string());
  bbip::codegen::write(g, out);
  std::printf(
      "bbip codegen: wrote %s/model_dims.hpp and %s/model_data.cpp (namespace bbip::model::%s)\n",
      out.c_str(), out.c_str(), name.c_str());
  return 0;
}

}  // namespace

namespace {

struct SynthArgs {
  SynthOptions options;
  std::string config;
  std::string population = "home";
  std::vector<CLI::Option*> counts;  // participants, demos per class, switching demos, glitches

  // The held-out people come as a test set: 6 people x 4 demos of each class and 24 switching
  // demos per transition by the same people, no glitches; a count given on the command line wins.
  void apply_population() {
    if (population != "heldout") return;
    options.population = Population::kHeldOut;
    int* fields[] = {&options.participants, &options.demos_per_class, &options.switching_demos};
    const int heldout[] = {6, 4, 24};
    for (std::size_t i = 0; i < 3; ++i) {
      if (counts[i]->count() == 0) *fields[i] = heldout[i];
    }
    if (counts[3]->count() == 0) options.outlier_fraction = 0.0;
    options.switching_participants = options.participants;
  }
};

CLI::App* add_synth(CLI::App& app, SynthArgs& a) {
  SynthOptions& synth = a.options;
  auto* s = app.add_subcommand("synth", "write the simulated hug demonstration dataset");
  s->add_option("--out", synth.out, "output dataset directory")->required();
  s->add_option("--seed", synth.seed, "random seed (same seed, same bytes)")->capture_default_str();
  a.counts.push_back(
      s->add_option("--participants", synth.participants, "people in the training pool")
          ->capture_default_str()
          ->check(CLI::Range(1, 99)));
  a.counts.push_back(
      s->add_option("--demos-per-class", synth.demos_per_class, "demos per person and class")
          ->capture_default_str()
          ->check(CLI::Range(1, 99)));
  a.counts.push_back(
      s->add_option("--switching-demos", synth.switching_demos, "switching demos per transition")
          ->capture_default_str()
          ->check(CLI::Range(0, 999)));
  s->add_option("--rate", synth.rate_hz,
                "frame rate of the demos, Hz (the same hugs at any rate; the model ticks at its "
                "own rate, filter.tick_rate_hz)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  a.counts.push_back(s->add_option("--outlier-fraction", synth.outlier_fraction,
                                   "fraction of non-switching demos with an injected marker glitch")
                         ->capture_default_str()
                         ->check(CLI::Range(0.0, 1.0)));
  s->add_option("--population", a.population,
                "home: the training pool and switching people; heldout: a test set of new people "
                "no default was chosen on (6 people x 4 demos per class, 24 switching demos per "
                "transition by them; docs/dataset.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"home", "heldout"}));
  s->add_option("--unswitched", synth.unswitched_out,
                "also write each switching demo's twin without the switch here (same person and "
                "noise; for host_tools/scripts/switch_bound.py)");
  s->add_option("--config", a.config, "model config naming the robot (default: hug_default)");
  s->add_flag("--overwrite", synth.overwrite,
              "replace an earlier bbip synth dataset in --out (and --unswitched); a folder that "
              "is not empty is refused otherwise");

  return s;
}

struct TrainArgs {
  std::string data, config, out;
  bool single_class = false;
};

CLI::App* add_train(CLI::App& app, TrainArgs& a) {
  auto* t = app.add_subcommand("train", "learn a model from a dataset and write the blob");
  t->add_option("--data", a.data, "dataset directory")->required();
  t->add_option("--config", a.config, "model config (default: hug_default)");
  t->add_option("--out", a.out, "output blob (the split manifest goes beside it)")->required();
  t->add_flag("--single-class", a.single_class, "merge all classes: the plain BIP baseline");
  return t;
}

struct TuneArgs {
  std::string data, config, out;
  TuneOptions options;
  bool no_bip = false;
};

CLI::App* add_tune(CLI::App& app, TuneArgs& a) {
  auto* t = app.add_subcommand(
      "tune", "choose the basis and noise settings of B-BIP and BIP by cross-validation");
  t->add_option("--data", a.data, "dataset directory (its class demos; switching demos unused)")
      ->required();
  t->add_option("--config", a.config, "the config to start from (default: hug_default)");
  t->add_option("--out", a.out, "the tuned config to write (the table goes beside it, .md)")
      ->required();
  t->add_option("--folds", a.options.folds, "folds (fewer when there are fewer people)")
      ->capture_default_str()
      ->check(CLI::Range(2, 20));
  t->add_option("--seed", a.options.seed, "seed of the demo folds and the filter's noise")
      ->capture_default_str();
  t->add_flag("--no-bip", a.no_bip, "tune B-BIP only");
  return t;
}

int run_tune(TuneArgs a) {
  const Config cfg =
      load_config(a.config.empty() ? default_config_path() : std::filesystem::path(a.config));
  std::printf("bbip tune: reading %s (config %s)\n", a.data.c_str(), cfg.path.c_str());
  const Dataset ds = read_dataset(a.data, cfg.columns, false);
  a.options.bip = !a.no_bip;
  tune_and_write(ds, cfg, a.options, a.out, a.data);
  return 0;
}

struct CodegenArgs {
  std::string blob, out, name = "model";
};

CLI::App* add_codegen(CLI::App& app, CodegenArgs& a) {
  auto* cg =
      app.add_subcommand("codegen", "generate model_dims.hpp and model_data.cpp from a blob");
  cg->add_option("blob", a.blob, "model blob")->required();
  cg->add_option("--out", a.out, "output directory")->required();
  cg->add_option("--name", a.name, "C++ namespace: bbip::model::<name>")->capture_default_str();
  return cg;
}

CLI::App* add_drive_sim(CLI::App& app, DriveSimArgs& a) {
  auto* c = app.add_subcommand(
      "drive-sim", "simulated CiA 402 joint drives on a CAN interface (until SIGINT/SIGTERM)");
  c->add_option("--can", a.can, "CAN interface (e.g. vcan0)")->required();
  c->add_option("--nodes", a.nodes, "node ids, FIRST-LAST")->capture_default_str();
  c->add_option("--initial-counts", a.initial_counts, "every drive's position at power-on")
      ->capture_default_str();
  c->add_option("--counts-per-rev", a.counts_per_rev, "encoder counts per joint revolution")
      ->capture_default_str();
  c->add_option("--max-speed", a.max_speed,
                "a target step faster than this (rad/s at --tick-hz) is a following-error fault "
                "(0: off)")
      ->capture_default_str();
  c->add_option("--tick-hz", a.tick_hz, "the SYNC rate for --max-speed")->capture_default_str();
  c->add_option("--duration", a.duration_s, "stop after this many seconds (0: on a signal)");
  c->add_option("--fault", a.faults, "NODE@SECONDS: that drive faults (EMCY 0x2310)");
  c->add_option("--silence", a.silences,
                "NODE@SECONDS[:SECONDS]: that drive goes silent (no heartbeat, no PDO)");
  c->add_option("--reboot", a.reboots, "NODE@SECONDS: that drive reboots");
  return c;
}

CLI::App* add_mocap_play(CLI::App& app, MocapPlayArgs& a) {
  auto* c = app.add_subcommand(
      "mocap-play", "send a demo's observed DoFs as the mocap bridge's frames at the demo's rate");
  c->add_option("--can", a.can, "CAN interface (e.g. vcan0)")->required();
  c->add_option("demo", a.demo, "demo CSV")->required();
  c->add_option("--model", a.model, "the model whose observed DoFs to send (default: embedded)");
  c->add_option("--start-delay", a.start_delay_s, "seconds before the first sample");
  c->add_option("--pause-at", a.pause_at_s, "leave out the samples from this demo time...");
  c->add_option("--pause-for", a.pause_for_s, "...for this many seconds (a mocap loss)");
  c->add_option("--first-sequence", a.first_sequence, "the first sample's sequence number");
  return c;
}

struct EvalArgs {
  EvalOptions options;
  bool no_figures = false;
};

CLI::App* add_eval(CLI::App& app, EvalArgs& a) {
  EvalOptions& ev = a.options;
  auto* ev_cmd = app.add_subcommand(
      "eval", "the paper's Table II: B-BIP, BIP, ProMP and LSTM on validation and switching demos");
  ev_cmd->add_option("--data", ev.data, "dataset directory")->required();
  ev_cmd->add_option("--config", ev.config, "model config YAML (default: hug_default.yaml)");
  ev_cmd->add_option("--out", ev.out, "output directory")->required();
  ev_cmd->add_option(
      "--test-dir", ev.test_dir,
      "test dataset (class folders and switching/); default: the trainer's validation "
      "split and <data>/switching");
  ev_cmd
      ->add_option("--methods", ev.methods,
                   "comma-separated subset of B-BIP,BIP,ProMP,LSTM (default: all four) and "
                   "B-BIP-paper (LDA-only class posterior)")
      ->delimiter(',');
  ev_cmd->add_option("--lstm-epochs", ev.lstm_epochs, "LSTM training epochs")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  ev_cmd->add_option("--seed", ev.seed, "LSTM seed")->capture_default_str();
  ev_cmd
      ->add_option("--filter-seed", ev.filter_seed,
                   "noise seed of the firmware filters (B-BIP, B-BIP-paper, BIP)")
      ->capture_default_str();
  ev_cmd->add_flag("--no-figures", a.no_figures, "skip the figures");
  ev_cmd->add_flag("--tune", ev.tune,
                   "choose B-BIP's and BIP's basis and noise settings first by cross-validation "
                   "over the training demos (bbip tune; <out>/tuned.yaml)");
  return ev_cmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bbip: Blending Bayesian Interaction Primitives, host tools"};
  app.require_subcommand(1);
  SynthArgs synth;
  auto* s = add_synth(app, synth);
  std::string data_dir, data_config;
  auto* d = app.add_subcommand("data", "read a dataset (validating every file) and summarise it");
  d->add_option("--data", data_dir, "dataset directory")->required();
  d->add_option("--config", data_config, "model config (default: hug_default)");
  TrainArgs train;
  auto* t = add_train(app, train);
  TuneArgs tn;
  auto* tn_cmd = add_tune(app, tn);
  std::string inspect_path;
  auto* in = app.add_subcommand("inspect", "print and verify a model blob (exit 1 if bad)");
  in->add_option("blob", inspect_path, "model blob")->required();
  CodegenArgs cg;
  auto* cg_cmd = add_codegen(app, cg);
  ReplayArgs rp;
  auto* r = app.add_subcommand(
      "replay", "run the firmware's controller over recorded demos (at the model's tick rate)");
  add_replay_options(*r, rp);
  EvalArgs ev;
  auto* ev_cmd = add_eval(app, ev);
  DriveSimArgs ds;
  auto* ds_cmd = add_drive_sim(app, ds);
  MocapPlayArgs mp;
  auto* mp_cmd = add_mocap_play(app, mp);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*s) {
      synth.apply_population();
      return run_synth(synth.options, synth.config);
    }
    if (*d) return run_data(data_dir, data_config);
    if (*t) return run_train(train.data, train.config, train.out, train.single_class);
    if (*tn_cmd) return run_tune(tn);
    if (*in) return run_inspect(inspect_path);
    if (*cg_cmd) return run_codegen(cg.blob, cg.out, cg.name);
    if (*r) return run_replay(rp);
    if (*ds_cmd) return run_drive_sim(ds);
    if (*mp_cmd) return run_mocap_play(mp);
    if (*ev_cmd) {
      ev.options.figures = !ev.no_figures;
      return run_eval(ev.options);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bbip: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
