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
Eigen::MatrixXd frame_predictions(const ReplayResult& r, const Demo& d, Eigen::MatrixXd* probs) {
  const auto T = d.observed.rows();
  const auto dc = static_cast<Eigen::Index>(r.rows.front().controlled.size());
  const auto nc = static_cast<Eigen::Index>(r.rows.front().class_probability.size());
  Eigen::MatrixXd out(T, dc);
  if (probs != nullptr) probs->resize(T, nc);
  for (Eigen::Index f = 0; f < T; ++f) {
    auto k = static_cast<long>(std::lround((d.t(f) - d.t(0)) / r.tick_period_s));
    k = std::clamp<long>(k, 0, static_cast<long>(r.rows.size()) - 1);
    const auto& row = r.rows[static_cast<std::size_t>(k)];
    for (Eigen::Index j = 0; j < dc; ++j)
      out(f, j) = row.controlled[static_cast<std::size_t>(j)];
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

}  // namespace

int run_eval(const EvalOptions& opt) {
  const auto t0 = Clock::now();
  const Config cfg = load_config(opt.config.empty() ? default_config_path() : opt.config);
  // B-BIP-paper: B-BIP with the paper's LDA-only class posterior (ensemble evidence weight 0).
  const std::set<std::string> known = {"B-BIP", "B-BIP-paper", "BIP", "ProMP", "LSTM"};
  std::vector<std::string> methods = opt.methods;
  if (methods.empty()) methods = {"B-BIP", "BIP", "ProMP", "LSTM"};
  for (const auto& m : methods) {
    if (known.count(m) == 0) throw std::runtime_error("eval: unknown method '" + m + "'");
  }
  fs::create_directories(opt.out);
  std::printf("bbip eval: reading %s\n", opt.data.string().c_str());
  const Dataset data = read_dataset(opt.data, cfg.columns, opt.test_dir.empty());
  if (data.classes.empty()) throw std::runtime_error(opt.data.string() + ": no class folders");
  // The test set is read before anything is trained, so a bad --test-dir fails at once.
  Dataset test_data;
  if (!opt.test_dir.empty()) test_data = read_dataset(opt.test_dir, cfg.columns, true);

  // 1) Train B-BIP and BIP (the same split: validation demos are never trained on).
  TrainReport rep, rep_bip;
  const TrainedModel bbip_model = train(data, cfg, {}, &rep);
  const TrainedModel bip_model = train(data, cfg, {true}, &rep_bip);
  const fs::path models = opt.out / "models";
  fs::create_directories(models);
  const auto blob = bbip_model.to_blob();
  const auto blob_bip = bip_model.to_blob();
  write_file_bytes((models / "bbip.blob").string(), blob);
  write_file_bytes((models / "bip.blob").string(), blob_bip);
  write_split_manifest(split_manifest_path(models / "bbip.blob"), opt.data, cfg, {}, rep,
                       verify_or_throw(blob, "B-BIP").model_id);
  write_split_manifest(split_manifest_path(models / "bip.blob"), opt.data, cfg, {true}, rep_bip,
                       verify_or_throw(blob_bip, "BIP").model_id);
  std::printf("  trained B-BIP (%d classes, %d members) and BIP (%d members) in %.1f s\n",
              bbip_model.classes(), bbip_model.members(), bip_model.members(), seconds_since(t0));

  // 2) Training and test demos.
  std::map<std::string, const Demo*> by_name;
  for (const auto& d : data.demos)
    by_name[d.path.lexically_relative(data.root).generic_string()] = &d;
  std::vector<const Demo*> training;
  std::vector<TestDemo> tests;
  for (const auto& [cls, split] : rep.split) {
    for (const auto& n : split.train)
      training.push_back(by_name.at(n));
    if (opt.test_dir.empty()) {
      for (const auto& n : split.validation)
        tests.push_back({by_name.at(n), "non_switching", n});
    }
  }
  if (!opt.test_dir.empty()) {
    for (const auto& d : test_data.demos)
      tests.push_back({&d, "non_switching", d.path.lexically_relative(test_data.root).string()});
  }
  const Dataset& sw = opt.test_dir.empty() ? data : test_data;
  for (const auto& d : sw.switching) {
    tests.push_back({&d, d.label, d.path.lexically_relative(sw.root / "switching").string()});
  }
  if (tests.empty()) throw std::runtime_error("eval: no test demos");
  std::printf("  %zu training demos, %zu test demos\n", training.size(), tests.size());

  // 3) Predictions per method and test demo.
  std::map<std::string, std::vector<Eigen::MatrixXd>> pred;
  std::vector<Eigen::MatrixXd> bbip_probs(tests.size());
  const auto progress = [&tests](const std::string& m, std::size_t i, Clock::time_point since) {
    if ((i + 1) % 25 == 0 || i + 1 == tests.size()) {
      std::printf("  %-5s %zu/%zu demos (%.0f s)\n", m.c_str(), i + 1, tests.size(),
                  seconds_since(since));
      std::fflush(stdout);
    }
  };
  for (const auto& m : methods) {
    const auto tm = Clock::now();
    auto& out = pred[m];
    out.resize(tests.size());
    if (m == "B-BIP" || m == "B-BIP-paper" || m == "BIP") {
      const bool multi = m != "BIP";
      const auto& b = multi ? blob : blob_bip;
      fw::ControllerConfig cc;
      cc.filter.seed = opt.filter_seed;
      if (m == "B-BIP-paper") {  // the paper's: per-frame LDA posterior, not smoothed
        cc.filter.class_evidence = fw::ClassEvidence::kLda;
        cc.filter.class_smoothing_ticks = 0.0f;
      }
      const auto engine = make_replay_engine(b, cc);
      for (std::size_t i = 0; i < tests.size(); ++i) {
        const ReplayResult r = engine->run(read_csv(tests[i].demo->path));
        out[i] = frame_predictions(r, *tests[i].demo, m == "B-BIP" ? &bbip_probs[i] : nullptr);
        progress(m, i, tm);
      }
    } else if (m == "ProMP") {
      PrompSettings ps;
      ps.basis_centres = bbip_model.basis_centres;
      ps.basis_width = bbip_model.basis_width;
      ps.ridge = cfg.train.ridge;
      ps.measurement_noise = bip_model.measurement_noise.diagonal();
      const PrompModel promp(training, ps);
      for (std::size_t i = 0; i < tests.size(); ++i) {
        out[i] = promp.predict(*tests[i].demo);
        progress(m, i, tm);
      }
    } else {  // LSTM, by PyTorch
      const fs::path dir = opt.out / "lstm";
      fs::create_directories(dir / "pred");
      {
        std::ofstream tr(dir / "train.txt"), te(dir / "test.txt");
        for (const auto* d : training)
          tr << fs::absolute(d->path).string() << "\n";
        for (std::size_t i = 0; i < tests.size(); ++i) {
          te << fs::absolute(tests[i].demo->path).string() << "\t"
             << fs::absolute(dir / "pred" / (std::to_string(i) + ".csv")).string() << "\n";
        }
      }
      const std::string cmd =
          "/usr/bin/python3 " + quote(script_path("lstm_baseline.py")) + " --train " +
          quote(dir / "train.txt") + " --test " + quote(dir / "test.txt") + " --observed " +
          join(cfg.columns.observed, ",") + " --controlled " + join(cfg.columns.controlled, ",") +
          " --epochs " + std::to_string(opt.lstm_epochs) + " --seed " + std::to_string(opt.seed);
      if (run_command(cmd) != 0) throw std::runtime_error("eval: the LSTM baseline failed");
      for (std::size_t i = 0; i < tests.size(); ++i) {
        const CsvTable t = read_csv(dir / "pred" / (std::to_string(i) + ".csv"));
        out[i] = t.values.rightCols(t.values.cols() - 1);
        if (out[i].rows() != tests[i].demo->controlled.rows() ||
            out[i].cols() != tests[i].demo->controlled.cols()) {
          throw std::runtime_error("eval: LSTM predictions do not match " +
                                   tests[i].demo->path.string());
        }
      }
      std::printf("  %-5s %zu/%zu demos (%.0f s)\n", m.c_str(), tests.size(), tests.size(),
                  seconds_since(tm));
    }
  }

  // 4) Per-demo MSE (all controlled DoFs, all frames) and traces of the switching demos.
  {
    std::ofstream f(opt.out / "per_demo.csv");
    // Also the MSE in each tenth of the demo's frames, and for B-BIP the mean probability of the
    // demo's own class there (non-switching demos), ';'-separated.
    f << "method,test_set,demo,frames,mse,mse_by_tenth,p_true_by_tenth\n";
    char buf[64];
    for (const auto& m : methods) {
      for (std::size_t i = 0; i < tests.size(); ++i) {
        const Eigen::MatrixXd e = pred[m][i] - tests[i].demo->controlled;
        const Eigen::VectorXd per_frame = e.array().square().rowwise().mean();
        std::snprintf(buf, sizeof buf, "%.9g", per_frame.mean());
        f << m << "," << tests[i].set << "," << tests[i].name << "," << e.rows() << "," << buf
          << ",";
        const auto it = std::find(bbip_model.class_names.begin(), bbip_model.class_names.end(),
                                  tests[i].demo->label);
        const bool p_true = m == "B-BIP" && it != bbip_model.class_names.end();
        std::string pt;
        const Eigen::Index T = e.rows();
        for (Eigen::Index b = 0; b < 10; ++b) {
          const Eigen::Index lo = b * T / 10, hi = std::max((b + 1) * T / 10, lo + 1);
          const Eigen::Index n = std::min(hi, T) - lo;
          std::snprintf(buf, sizeof buf, "%s%.6g", b > 0 ? ";" : "",
                        per_frame.segment(lo, n).mean());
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
        for (Eigen::Index o = 0; o < pred[m][i].cols(); ++o)
          put(pred[m][i](k, o));
        ee(pred[m][i].row(k));
      }
      if (pred.count("B-BIP") > 0) {
        for (Eigen::Index c = 0; c < bbip_probs[i].cols(); ++c)
          put(bbip_probs[i](k, c));
      }
      f << "\n";
    }
  }
  // The LDA (Fig. 6, right): projection, class means and spread of the training frames in it.
  {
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
  std::printf("  predictions done in %.0f s; writing the report\n", seconds_since(t0));
  const std::string cmd = "/usr/bin/python3 " + quote(script_path("eval_report.py")) + " --eval " +
                          quote(opt.out) + (opt.figures ? "" : " --no-figures") +
                          (cfg.robot.urdf.empty() ? "" : " --urdf " + quote(cfg.robot.urdf));
  if (run_command(cmd) != 0) throw std::runtime_error("eval: the report script failed");
  std::printf("bbip eval: done in %.0f s; see %s\n", seconds_since(t0),
              (opt.out / "results.md").string().c_str());
  return 0;
}

}  // namespace bbip::host
