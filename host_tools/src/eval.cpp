// bbip eval (see eval.hpp). B-BIP and BIP run through the firmware filter (the replay harness),
// ProMP through promp.cpp, the LSTM through host_tools/scripts/lstm_baseline.py (PyTorch); the
// metrics, significance tests and figures come from host_tools/scripts/eval_report.py.
#include "bbip/host/eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "bbip/fw/kinematics.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/promp.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/host/train.hpp"
#include "bbip/host/tune.hpp"
#include "bbip/host/urdf_model.hpp"

namespace bbip::host {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct TestDemo {
  const Demo* demo = nullptr;
  std::string set;   // non_switching, or the switching folder's name
  std::string name;  // path relative to its dataset root, e.g. left_high/p01_d03.csv
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Controlled predictions per demo frame from a replay (its ticks run from the first frame).
Eigen::MatrixXd frame_predictions(const ReplayResult& r, const Demo& d, Eigen::MatrixXd* probs,
                                  bool command = false) {
  const auto T = d.observed.rows();
  const auto dc = static_cast<Eigen::Index>(r.rows.front().controlled.size());
  const auto nc = static_cast<Eigen::Index>(r.rows.front().class_probability.size());
  Eigen::MatrixXd out(T, dc);
  if (probs != nullptr) probs->resize(T, nc);
  for (Eigen::Index f = 0; f < T; ++f) {
    long k = tick_of(d.t(0), d.t(f), r.tick_period_s);
    k = std::clamp<long>(k, 0, static_cast<long>(r.rows.size()) - 1);
    const auto& row = r.rows[static_cast<std::size_t>(k)];
    const std::vector<double>& v = command ? row.command : row.controlled;
    for (Eigen::Index j = 0; j < dc; ++j)
      out(f, j) = v[static_cast<std::size_t>(j)];
    if (probs != nullptr) {
      for (Eigen::Index c = 0; c < nc; ++c)
        (*probs)(f, c) = row.class_probability[static_cast<std::size_t>(c)];
    }
  }
  return out;
}

// End-effector height of a chain for joint values q (the firmware's forward kinematics), for
// chains of 1..N joints: the chain length picks the fixed-size instantiation.
template <int N>
double tip_z(const ChainDescription& chain, const Eigen::VectorXd& q) {
  if (q.size() == N) {
    const Eigen::Matrix<double, N, 1> qn = q;
    return fw::tip_position(chain.to_arm_chain<N>(), qn).z();
  }
  if constexpr (N > 1) {
    return tip_z<N - 1>(chain, q);
  } else {
    throw std::runtime_error("eval: chains of 1..8 joints are supported");
  }
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i > 0 ? sep : "") + v[i];
  return s;
}

std::string safe_name(std::string s) {
  for (char& c : s) {
    if (c == '/') c = '_';
  }
  return s;
}

std::string script_path(const char* name) {
  return (fs::path(BBIP_SOURCE_DIR) / "host_tools/scripts" / name).string();
}

int run_command(const std::string& cmd) {
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  return rc;
}

// One shell word: single quotes, and each ' inside as '\'' (close, escaped quote, reopen).
std::string quote(const fs::path& p) {
  std::string out = "'";
  for (const char ch : p.string()) {
    if (ch == '\'') {
      out += "'\\''";
    } else {
      out += ch;
    }
  }
  return out + "'";
}

// Everything one evaluation shares: options, config, the two trained models, the demos and
// every method's predictions (per test demo: frames x controlled DoFs).
struct Evaluation {
  EvalOptions opt;
  Config cfg;
  std::vector<std::string> methods;
  TrainReport rep, rep_bip;
  TrainedModel bbip_model, bip_model;
  std::vector<std::uint8_t> blob, blob_bip;
  Dataset data, test_data;
  std::vector<const Demo*> training;
  std::vector<TestDemo> tests;
  std::map<std::string, std::vector<Eigen::MatrixXd>> pred;
  std::vector<Eigen::MatrixXd> bbip_probs;  // B-BIP's class probabilities per test demo
  // B-BIP's gated command (the method "B-BIP-gated" when the model has a safety model), and what
  // the gate did over the test demos.
  std::vector<Eigen::MatrixXd> bbip_commands;
  CommandCheck gate_check;
  long gate_ticks = 0, gate_stopped = 0;
  bool gated = false;
};

std::vector<std::string> checked_methods(const std::vector<std::string>& asked) {
  // B-BIP-paper: B-BIP with the paper's per-frame LDA class posterior.
  const std::set<std::string> known = {"B-BIP", "B-BIP-paper", "BIP", "ProMP", "LSTM"};
  std::vector<std::string> methods = asked;
  if (methods.empty()) methods = {"B-BIP", "BIP", "ProMP", "LSTM"};
  for (const auto& m : methods) {
    if (known.count(m) == 0) throw std::runtime_error("eval: unknown method '" + m + "'");
  }
  return methods;
}

// B-BIP and BIP with the same split (validation demos are never trained on), their blobs and
// split manifests in <out>/models.
void train_models(Evaluation& ev, Clock::time_point t0) {
  ev.bbip_model = train(ev.data, ev.cfg, {}, &ev.rep);
  ev.bip_model = train(ev.data, ev.cfg, {true}, &ev.rep_bip);
  const fs::path models = ev.opt.out / "models";
  fs::create_directories(models);
  ev.blob = ev.bbip_model.to_blob();
  ev.blob_bip = ev.bip_model.to_blob();
  write_file_bytes((models / "bbip.blob").string(), ev.blob);
  write_file_bytes((models / "bip.blob").string(), ev.blob_bip);
  write_split_manifest(split_manifest_path(models / "bbip.blob"), ev.opt.data, ev.cfg, {}, ev.rep,
                       verify_or_throw(ev.blob, "B-BIP").model_id);
  write_split_manifest(split_manifest_path(models / "bip.blob"), ev.opt.data, ev.cfg, {true},
                       ev.rep_bip, verify_or_throw(ev.blob_bip, "BIP").model_id);
  std::printf("  trained B-BIP (%d classes, %d members) and BIP (%d members) in %.1f s\n",
              ev.bbip_model.classes(), ev.bbip_model.members(), ev.bip_model.members(),
              seconds_since(t0));
}

// The training demos (the split's) and the test demos: the validation split, or --test-dir's
// class demos, and the switching folders.
void select_demos(Evaluation& ev) {
  std::map<std::string, const Demo*> by_name;
  for (const auto& d : ev.data.demos)
    by_name[d.path.lexically_relative(ev.data.root).generic_string()] = &d;
  const bool own_split = ev.opt.test_dir.empty();
  for (const auto& [cls, split] : ev.rep.split) {
    for (const auto& n : split.train)
      ev.training.push_back(by_name.at(n));
    if (own_split) {
      for (const auto& n : split.validation)
        ev.tests.push_back({by_name.at(n), "non_switching", n});
    }
  }
  if (!own_split) {
    for (const auto& d : ev.test_data.demos) {
      ev.tests.push_back(
          {&d, "non_switching", d.path.lexically_relative(ev.test_data.root).string()});
    }
  }
  const Dataset& sw = own_split ? ev.data : ev.test_data;
  for (const auto& d : sw.switching)
    ev.tests.push_back({&d, d.label, d.path.lexically_relative(sw.root / "switching").string()});
  if (ev.tests.empty()) throw std::runtime_error("eval: no test demos");
  std::printf("  %zu training demos, %zu test demos\n", ev.training.size(), ev.tests.size());
}

void progress(const std::string& m, std::size_t i, std::size_t n, Clock::time_point since) {
  if ((i + 1) % 25 == 0 || i + 1 == n) {
    std::printf("  %-5s %zu/%zu demos (%.0f s)\n", m.c_str(), i + 1, n, seconds_since(since));
    std::fflush(stdout);
  }
}

// B-BIP, B-BIP-paper and BIP: the firmware's controller over each test demo.
std::vector<Eigen::MatrixXd> predict_filter(Evaluation& ev, const std::string& m) {
  const auto tm = Clock::now();
  fw::ControllerConfig cc;
  cc.filter.seed = ev.opt.filter_seed;
  if (m == "B-BIP-paper") {  // the paper's: per-frame LDA posterior, not smoothed
    cc.filter.class_evidence = fw::ClassEvidence::kLda;
    cc.filter.class_smoothing_ticks = 0.0f;
  }
  const auto engine = make_replay_engine(m == "BIP" ? ev.blob_bip : ev.blob, cc);
  std::vector<Eigen::MatrixXd> out(ev.tests.size());
  const bool gated = m == "B-BIP" && engine->gated();
  if (gated) {
    ev.gated = true;
    ev.bbip_commands.assign(ev.tests.size(), Eigen::MatrixXd());
  }
  for (std::size_t i = 0; i < ev.tests.size(); ++i) {
    const ReplayResult r = engine->run(read_csv(ev.tests[i].demo->path));
    out[i] = frame_predictions(r, *ev.tests[i].demo, m == "B-BIP" ? &ev.bbip_probs[i] : nullptr);
    if (gated) {
      ev.bbip_commands[i] = frame_predictions(r, *ev.tests[i].demo, nullptr, true);
      ev.gate_check.add(r.command_check);
      ev.gate_ticks += static_cast<long>(r.rows.size());
      ev.gate_stopped += r.gate.braking + r.gate.held;
    }
    progress(m, i, ev.tests.size(), tm);
  }
  return out;
}

// ProMP with B-BIP's basis and BIP's noise, on the same training demos.
std::vector<Eigen::MatrixXd> predict_promp(const Evaluation& ev) {
  const auto tm = Clock::now();
  PrompSettings ps;
  ps.basis_centres = ev.bbip_model.basis_centres;
  ps.basis_width = ev.bbip_model.basis_width;
  ps.ridge = ev.cfg.train.ridge;
  ps.measurement_noise = ev.bip_model.measurement_noise.diagonal();
  const PrompModel promp(ev.training, ps);
  std::vector<Eigen::MatrixXd> out(ev.tests.size());
  for (std::size_t i = 0; i < ev.tests.size(); ++i) {
    out[i] = promp.predict(*ev.tests[i].demo);
    progress("ProMP", i, ev.tests.size(), tm);
  }
  return out;
}

// The LSTM, by PyTorch (host_tools/scripts/lstm_baseline.py), through files in <out>/lstm.
std::vector<Eigen::MatrixXd> predict_lstm(const Evaluation& ev) {
  const auto tm = Clock::now();
  const fs::path dir = ev.opt.out / "lstm";
  fs::create_directories(dir / "pred");
  {
    std::ofstream tr(dir / "train.txt"), te(dir / "test.txt");
    for (const auto* d : ev.training)
      tr << fs::absolute(d->path).string() << "\n";
    for (std::size_t i = 0; i < ev.tests.size(); ++i) {
      te << fs::absolute(ev.tests[i].demo->path).string() << "\t"
         << fs::absolute(dir / "pred" / (std::to_string(i) + ".csv")).string() << "\n";
    }
  }
  const auto& cols = ev.cfg.columns;
  const std::string cmd =
      "/usr/bin/python3 " + quote(script_path("lstm_baseline.py")) + " --train " +
      quote(dir / "train.txt") + " --test " + quote(dir / "test.txt") + " --observed " +
      join(cols.observed, ",") + " --controlled " + join(cols.controlled, ",") + " --epochs " +
      std::to_string(ev.opt.lstm_epochs) + " --seed " + std::to_string(ev.opt.seed);
  if (run_command(cmd) != 0) throw std::runtime_error("eval: the LSTM baseline failed");
  std::vector<Eigen::MatrixXd> out(ev.tests.size());
  for (std::size_t i = 0; i < ev.tests.size(); ++i) {
    const CsvTable t = read_csv(dir / "pred" / (std::to_string(i) + ".csv"));
    out[i] = t.values.rightCols(t.values.cols() - 1);
    if (out[i].rows() != ev.tests[i].demo->controlled.rows() ||
        out[i].cols() != ev.tests[i].demo->controlled.cols()) {
      throw std::runtime_error("eval: LSTM predictions do not match " +
                               ev.tests[i].demo->path.string());
    }
  }
  std::printf("  %-5s %zu/%zu demos (%.0f s)\n", "LSTM", ev.tests.size(), ev.tests.size(),
              seconds_since(tm));
  return out;
}

// <out>/per_demo.csv: per method and test demo the MSE over all controlled DoFs and frames.
void write_per_demo(const Evaluation& ev) {
  const auto& opt = ev.opt;
  const auto& methods = ev.methods;
  const auto& bbip_model = ev.bbip_model;
  const auto& tests = ev.tests;
  const auto& pred = ev.pred;
  const auto& bbip_probs = ev.bbip_probs;
  std::ofstream f(opt.out / "per_demo.csv");
  // Also the MSE in each tenth of the demo's frames, and for B-BIP the mean probability of the
  // demo's own class there (non-switching demos), ';'-separated.
  f << "method,test_set,demo,frames,mse,mse_by_tenth,p_true_by_tenth\n";
  char buf[64];
  for (const auto& m : methods) {
    for (std::size_t i = 0; i < tests.size(); ++i) {
      const Eigen::MatrixXd e = pred.at(m)[i] - tests[i].demo->controlled;
      const Eigen::VectorXd per_frame = e.array().square().rowwise().mean();
      std::snprintf(buf, sizeof buf, "%.9g", per_frame.mean());
      f << m << "," << tests[i].set << "," << tests[i].name << "," << e.rows() << "," << buf << ",";
      const auto it = std::find(bbip_model.class_names.begin(), bbip_model.class_names.end(),
                                tests[i].demo->label);
      const bool p_true = m == "B-BIP" && it != bbip_model.class_names.end();
      std::string pt;
      const Eigen::Index T = e.rows();
      for (Eigen::Index b = 0; b < 10; ++b) {
        const Eigen::Index lo = b * T / 10, hi = std::max((b + 1) * T / 10, lo + 1);
        const Eigen::Index n = std::min(hi, T) - lo;
        std::snprintf(buf, sizeof buf, "%s%.6g", b > 0 ? ";" : "", per_frame.segment(lo, n).mean());
        f << buf;
        if (p_true) {
          const auto c = static_cast<Eigen::Index>(it - bbip_model.class_names.begin());
          std::snprintf(buf, sizeof buf, "%s%.4f", b > 0 ? ";" : "",
                        bbip_probs[i].col(c).segment(lo, n).mean());
          pt += buf;
        }
      }
      f << "," << pt << "\n";
    }
  }
}

// One trace per test demo: the switching demos' in traces/, the non-switching ones' in
// traces/non_switching/, with robot end-effector heights (Fig. 5) when the config names a robot
// with two chains whose joints are controlled columns.
void write_traces(const Evaluation& ev) {
  const auto& opt = ev.opt;
  const auto& cfg = ev.cfg;
  const auto& methods = ev.methods;
  const auto& bbip_model = ev.bbip_model;
  const auto& tests = ev.tests;
  const auto& pred = ev.pred;
  const auto& bbip_probs = ev.bbip_probs;
  // Robot end-effector heights (Fig. 5) when the config names a robot with two chains whose
  // joints are controlled columns, and the observed columns hold <chain side>_wrist_z.
  RobotDescription robot;
  std::vector<std::vector<int>> chain_cols;
  if (!cfg.robot.urdf.empty()) {
    robot = load_robot(cfg.robot.urdf, cfg.robot.chains);
    for (const auto& ch : robot.chains) {
      std::vector<int> cols;
      for (const auto& jn : ch.joint_names()) {
        const auto it = std::find(cfg.columns.controlled.begin(), cfg.columns.controlled.end(), jn);
        cols.push_back(it == cfg.columns.controlled.end()
                           ? -1
                           : static_cast<int>(it - cfg.columns.controlled.begin()));
      }
      chain_cols.push_back(cols);
    }
  }
  // One trace per test demo: the switching demos' in traces/, the non-switching ones' in
  // traces/non_switching/ (the report's command speeds read both; the figures only the first).
  // Written anew: traces left by an earlier run on other demos would join the report's speeds.
  const fs::path traces = opt.out / "traces";
  fs::remove_all(traces);
  fs::create_directories(traces / "non_switching");
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const Demo& d = *tests[i].demo;
    std::ofstream f((tests[i].set == "non_switching" ? traces / "non_switching" : traces) /
                    safe_name(tests[i].name));
    f << "t";
    for (const auto& n : cfg.columns.observed)
      f << "," << n;
    for (const auto& n : cfg.columns.controlled)
      f << ",truth:" << n;
    for (std::size_t c = 0; c < robot.chains.size(); ++c)
      f << ",truth:ee_z:" << robot.chains[c].tip;
    for (const auto& m : methods) {
      for (const auto& n : cfg.columns.controlled)
        f << "," << m << ":" << n;
      for (std::size_t c = 0; c < robot.chains.size(); ++c)
        f << "," << m << ":ee_z:" << robot.chains[c].tip;
    }
    if (pred.count("B-BIP") > 0) {
      for (const auto& n : bbip_model.class_names)
        f << ",p:" << n;
    }
    f << "\n";
    char buf[32];
    auto put = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.7g", v);
      f << buf;
    };
    auto ee = [&](const Eigen::RowVectorXd& q) {
      for (std::size_t c = 0; c < robot.chains.size(); ++c) {
        Eigen::VectorXd qc(static_cast<Eigen::Index>(chain_cols[c].size()));
        bool ok = true;
        for (std::size_t j = 0; j < chain_cols[c].size(); ++j) {
          ok = ok && chain_cols[c][j] >= 0;
          qc(static_cast<Eigen::Index>(j)) = ok ? q(chain_cols[c][j]) : 0.0;
        }
        put(ok ? tip_z<8>(robot.chains[c], qc) : std::nan(""));
      }
    };
    for (Eigen::Index k = 0; k < d.observed.rows(); ++k) {
      std::snprintf(buf, sizeof buf, "%.6f", d.t(k));
      f << buf;
      for (Eigen::Index o = 0; o < d.observed.cols(); ++o)
        put(d.observed(k, o));
      for (Eigen::Index o = 0; o < d.controlled.cols(); ++o)
        put(d.controlled(k, o));
      ee(d.controlled.row(k));
      for (const auto& m : methods) {
        for (Eigen::Index o = 0; o < pred.at(m)[i].cols(); ++o)
          put(pred.at(m)[i](k, o));
        ee(pred.at(m)[i].row(k));
      }
      if (pred.count("B-BIP") > 0) {
        for (Eigen::Index c = 0; c < bbip_probs[i].cols(); ++c)
          put(bbip_probs[i](k, c));
      }
      f << "\n";
    }
  }
}

// <out>/lda.csv (Fig. 6, right): the projection, class means and spread of the training frames.
void write_lda(const Evaluation& ev) {
  const auto& opt = ev.opt;
  const auto& cfg = ev.cfg;
  const auto& bbip_model = ev.bbip_model;
  const auto& training = ev.training;
  std::ofstream f(opt.out / "lda.csv");
  const auto& lda = bbip_model.lda;
  f << "kind,name";
  for (Eigen::Index k = 0; k < lda.projection.cols(); ++k)
    f << ",z" << k;
  f << "\n";
  char buf[32];
  for (Eigen::Index o = 0; o < lda.projection.rows(); ++o) {
    f << "projection," << cfg.columns.observed[static_cast<std::size_t>(o)];
    for (Eigen::Index k = 0; k < lda.projection.cols(); ++k) {
      std::snprintf(buf, sizeof buf, ",%.9g", lda.projection(o, k));
      f << buf;
    }
    f << "\n";
  }
  f << "mean,xbar";
  for (Eigen::Index o = 0; o < lda.mean.size(); ++o) {
    std::snprintf(buf, sizeof buf, ",%.9g", lda.mean(o));
    f << buf;
  }
  f << "\n";
  for (std::size_t c = 0; c < bbip_model.class_names.size(); ++c) {
    std::vector<Eigen::VectorXd> zs;
    for (const auto* d : training) {
      if (d->label != bbip_model.class_names[c]) continue;
      for (Eigen::Index k = 0; k < d->observed.rows(); k += 4)
        zs.push_back(lda.project(d->observed.row(k).transpose()));
    }
    if (zs.empty() || lda.projection.cols() == 0) continue;
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(zs[0].size());
    for (const auto& z : zs)
      mu += z;
    mu /= static_cast<double>(zs.size());
    Eigen::VectorXd sd = Eigen::VectorXd::Zero(mu.size());
    for (const auto& z : zs)
      sd += (z - mu).cwiseAbs2();
    sd = (sd / static_cast<double>(zs.size())).cwiseSqrt();
    const std::pair<const char*, const Eigen::VectorXd*> rows[] = {{"class_mean", &mu},
                                                                   {"class_sd", &sd}};
    for (const auto& [kind, v] : rows) {
      f << kind << "," << bbip_model.class_names[c];
      for (Eigen::Index k = 0; k < v->size(); ++k) {
        std::snprintf(buf, sizeof buf, ",%.9g", (*v)(k));
        f << buf;
      }
      f << "\n";
    }
  }
}

}  // namespace

int run_eval(const EvalOptions& opt) {
  const auto t0 = Clock::now();
  Evaluation ev;
  ev.opt = opt;
  ev.cfg = load_config(opt.config.empty() ? default_config_path() : opt.config);
  ev.methods = checked_methods(opt.methods);
  fs::create_directories(opt.out);
  std::printf("bbip eval: reading %s\n", opt.data.string().c_str());
  ev.data = read_dataset(opt.data, ev.cfg.columns, opt.test_dir.empty());
  if (ev.data.classes.empty()) throw std::runtime_error(opt.data.string() + ": no class folders");
  // The test set is read before anything is trained, so a bad --test-dir fails at once.
  if (!opt.test_dir.empty()) {
    ev.test_data = read_dataset(opt.test_dir, ev.cfg.columns, true);
    // The test demos come from there: train on every demo given (after outliers), none held back.
    ev.cfg.train.validation_fraction = 0.0;
    std::printf("  testing on %s: every demo of %s trains (no validation split)\n",
                opt.test_dir.string().c_str(), opt.data.string().c_str());
  }
  train_models(ev, t0);
  select_demos(ev);
  if (opt.tune) {
    // Cross-validation over the training demos only (never the test demos), then both models
    // again with what it chose, on the same split.
    std::printf("  tuning B-BIP and BIP on the %zu training demos\n", ev.training.size());
    const TuneResult tuned = tune_and_write(subset(ev.data, ev.training), ev.cfg, TuneOptions{},
                                            opt.out / "tuned.yaml", "the training demos");
    ev.cfg = tuned_config(ev.cfg, tuned);
    train_models(ev, t0);
  }
  ev.bbip_probs.resize(ev.tests.size());
  for (const auto& m : ev.methods) {
    if (m == "ProMP") {
      ev.pred[m] = predict_promp(ev);
    } else if (m == "LSTM") {
      ev.pred[m] = predict_lstm(ev);
    } else {
      ev.pred[m] = predict_filter(ev, m);
    }
  }
  if (ev.gated) {
    // B-BIP's gated command joins the tables as its own row (the report keeps it out of the
    // comparisons between methods), and what the gate did goes beside them.
    ev.pred["B-BIP-gated"] = ev.bbip_commands;
    ev.methods.insert(std::find(ev.methods.begin(), ev.methods.end(), "B-BIP") + 1, "B-BIP-gated");
    const CommandCheck& g = ev.gate_check;
    std::ofstream f(opt.out / "gate.json");
    f << "{\"ticks\": " << ev.gate_ticks << ", \"changed\": " << g.changed
      << ", \"braking_or_held\": " << ev.gate_stopped
      << ", \"peak_speed_over_limit\": " << g.worst_speed
      << ", \"peak_acceleration_over_limit\": " << g.worst_acceleration
      << ", \"ticks_outside_position_limits\": " << g.outside_position_limits
      << ", \"ticks_within_a_margin\": " << g.within_margin << ", \"mean_largest_deviation_rad\": "
      << g.deviation_sum / static_cast<double>(std::max(ev.gate_ticks, 1L)) << "}\n";
    std::printf(
        "  safety gate over the test demos (%ld ticks): changed %.1f %%, braking or held "
        "%ld; peak speed %.3f, acceleration %.3f x the limits; %d ticks outside a "
        "position limit, %d within a margin\n",
        ev.gate_ticks, 100.0 * static_cast<double>(g.changed) / static_cast<double>(ev.gate_ticks),
        ev.gate_stopped, g.worst_speed, g.worst_acceleration, g.outside_position_limits,
        g.within_margin);
  }
  write_per_demo(ev);
  write_traces(ev);
  write_lda(ev);
  std::printf("  predictions done in %.0f s; writing the report\n", seconds_since(t0));
  const std::string cmd =
      "/usr/bin/python3 " + quote(script_path("eval_report.py")) + " --eval " + quote(opt.out) +
      (opt.figures ? "" : " --no-figures") +
      (ev.cfg.robot.urdf.empty() ? "" : " --urdf " + quote(ev.cfg.robot.urdf)) +
      (ev.cfg.units.controlled.empty() ? "" : " --unit " + quote(ev.cfg.units.controlled));
  if (run_command(cmd) != 0) throw std::runtime_error("eval: the report script failed");
  std::printf("bbip eval: done in %.0f s; see %s\n", seconds_since(t0),
              (opt.out / "results.md").string().c_str());
  return 0;
}

}  // namespace bbip::host
