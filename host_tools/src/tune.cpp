#include "bbip/host/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bbip/blob/file_output.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/outliers.hpp"
#include "bbip/host/random.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/host/train.hpp"

namespace bbip::host {
namespace {

using Clock = std::chrono::steady_clock;

struct Folds {
  std::vector<const Demo*> demos;  // after outliers
  std::vector<CsvTable> tables;    // the same demos as read from disk, for the replay
  std::vector<int> fold;           // per demo
  int k = 0;
  std::string how;
};

Folds make_folds(const Dataset& data, const Config& config, const TuneOptions& o) {
  Folds f;
  for (const auto& cls : data.classes) {
    const auto demos = data.demos_of(cls);
    const auto out = find_outliers(demos, config.train.outlier_sigma);
    const std::set<std::size_t> bad(out.begin(), out.end());
    for (std::size_t i = 0; i < demos.size(); ++i) {
      if (bad.count(i) == 0) f.demos.push_back(demos[i]);
    }
  }
  std::set<std::string> people;
  bool named = true;
  for (const auto* d : f.demos) {
    const std::string p = person_of(*d);
    named = named && !p.empty();
    people.insert(p);
  }
  f.fold.assign(f.demos.size(), 0);
  if (named && people.size() >= 2) {
    f.k = std::min<int>(o.folds, static_cast<int>(people.size()));
    std::map<std::string, int> fold_of;
    int next = 0;
    for (const auto& p : people)
      fold_of[p] = next++ % f.k;
    for (std::size_t i = 0; i < f.demos.size(); ++i)
      f.fold[i] = fold_of[person_of(*f.demos[i])];
    f.how = std::to_string(f.k) + " folds by person (" + std::to_string(people.size()) + " people)";
  } else {
    std::size_t smallest = f.demos.size();
    for (const auto& cls : data.classes) {
      smallest = std::min<std::size_t>(
          smallest,
          static_cast<std::size_t>(std::count_if(f.demos.begin(), f.demos.end(),
                                                 [&](const Demo* d) { return d->label == cls; })));
    }
    f.k = std::min<int>(o.folds, static_cast<int>(smallest));
    if (f.k < 2)
      throw std::runtime_error("tune: every class needs at least 2 demos after outliers");
    for (const auto& cls : data.classes) {
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < f.demos.size(); ++i) {
        if (f.demos[i]->label == cls) idx.push_back(i);
      }
      RandomStream(o.seed ^ name_hash(cls)).shuffle(idx);
      for (std::size_t j = 0; j < idx.size(); ++j)
        f.fold[idx[j]] = static_cast<int>(j % static_cast<std::size_t>(f.k));
    }
    f.how = std::to_string(f.k) + " folds by demo (the file names do not say who)";
  }
  for (const auto* d : f.demos)
    f.tables.push_back(read_csv(d->path));
  return f;
}

// The mean over all held-out demos of the replay's MSE, each fold's model trained on the others.
double cv_mse(const Dataset& data, const Folds& f, const Config& base, const TrainSettings& s,
              bool single_class, std::uint64_t seed) {
  Config cfg = base;
  cfg.train = s;
  cfg.train.outlier_sigma = 0.0;  // dropped once, before the folds
  cfg.train.validation_fraction = 0.0;
  cfg.single_class_train.reset();
  auto one_fold = [&](int k) {
    std::vector<const Demo*> train_demos;
    for (std::size_t i = 0; i < f.demos.size(); ++i) {
      if (f.fold[i] != k) train_demos.push_back(f.demos[i]);
    }
    const Dataset tr = subset(data, train_demos);
    for (const auto& cls : tr.classes) {
      if (tr.demos_of(cls).empty()) {
        throw std::runtime_error("tune: fold " + std::to_string(k + 1) + " leaves class '" + cls +
                                 "' with no training demo; give each class more people");
      }
    }
    const TrainedModel m = train(tr, cfg, {single_class}, nullptr);
    fw::ControllerConfig cc;
    cc.filter.seed = seed;
    const auto engine = make_replay_engine(m.to_blob(), cc);
    double sum = 0.0;
    for (std::size_t i = 0; i < f.demos.size(); ++i) {
      if (f.fold[i] == k) sum += engine->run(f.tables[i]).mse;
    }
    return sum;
  };
  // The folds in parallel; summed in fold order, so the result does not depend on timing.
  std::vector<std::future<double>> parts;
  parts.reserve(static_cast<std::size_t>(f.k));
  for (int k = 0; k < f.k; ++k)
    parts.push_back(std::async(std::launch::async, one_fold, k));
  double sum = 0.0;
  for (auto& p : parts)
    sum += p.get();
  return sum / static_cast<double>(f.demos.size());
}

struct Parameter {
  const char* name;
  std::vector<double> (*candidates)(const TrainSettings&);
  void (*set)(TrainSettings&, double);
  double (*get)(const TrainSettings&);
};

std::vector<double> times(double v, std::initializer_list<double> factors) {
  std::vector<double> out;
  for (const double x : factors)
    out.push_back(v * x);
  return out;
}

const Parameter kParameters[] = {
    {"basis.count",
     [](const TrainSettings& s) {
       std::vector<double> out;
       for (const int d : {-4, -2, 0, 2, 4}) {
         const int c = s.basis_count + d;
         if (c >= 3 && c <= 32) out.push_back(c);
       }
       return out;
     },
     [](TrainSettings& s, double v) { s.basis_count = static_cast<int>(v); },
     [](const TrainSettings& s) { return static_cast<double>(s.basis_count); }},
    {"basis.width",
     [](const TrainSettings& s) {
       return times(s.basis_width, {0.25, 0.5, 1.0, 2.0, 4.0});
     },
     [](TrainSettings& s, double v) { s.basis_width = v; },
     [](const TrainSettings& s) { return s.basis_width; }},
    {"filter.measurement_noise_scale",
     [](const TrainSettings& s) {
       return times(s.measurement_noise_scale, {0.1, 1.0 / 3.0, 1.0, 3.0, 10.0});
     },
     [](TrainSettings& s, double v) { s.measurement_noise_scale = v; },
     [](const TrainSettings& s) { return s.measurement_noise_scale; }},
    {"filter.process_noise",
     [](const TrainSettings& s) {
       return times(s.process_noise, {0.1, 1.0 / 3.0, 1.0, 3.0, 10.0});
     },
     [](TrainSettings& s, double v) { s.process_noise = v; },
     [](const TrainSettings& s) { return s.process_noise; }},
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// One pass of coordinate descent for one method; appends its trials.
TrainSettings search(const Dataset& data, const Folds& f, const Config& config, bool single_class,
                     const TuneOptions& o, TuneResult& res, double* best_out) {
  const std::string method = single_class ? "BIP" : "B-BIP";
  TrainSettings cur = config.settings(single_class);
  auto score = [&](const TrainSettings& s, const char* parameter, double value) {
    const auto t0 = Clock::now();
    const double mse = cv_mse(data, f, config, s, single_class, o.seed);
    TuneTrial t{method, parameter, value,
                mse,    false,     std::chrono::duration<double>(Clock::now() - t0).count()};
    if (o.progress) {
      const std::string what = t.parameter == "start"
                                   ? std::string("the config's values")
                                   : std::string(parameter) + " " + number(value);
      o.progress("  " + method + " " + what + ": CV MSE " + number(mse) + " (" + number(t.seconds) +
                 " s)");
    }
    res.trials.push_back(t);
    return res.trials.size() - 1;
  };
  std::size_t at = score(cur, "start", 0.0);
  res.trials[at].taken = true;
  double best = res.trials[at].cv_mse;
  for (const auto& p : kParameters) {
    const double now = p.get(cur);
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    std::size_t pick = kNone;
    double pick_mse = best * (1.0 - o.min_improvement);
    for (const double v : p.candidates(cur)) {
      if (v == now) continue;
      TrainSettings s = cur;
      p.set(s, v);
      const std::size_t i = score(s, p.name, v);
      if (res.trials[i].cv_mse < pick_mse) {
        pick = i;
        pick_mse = res.trials[i].cv_mse;
      }
    }
    if (pick != kNone) {
      res.trials[pick].taken = true;
      p.set(cur, res.trials[pick].value);
      best = pick_mse;
    }
  }
  *best_out = best;
  return cur;
}

}  // namespace

std::string person_of(const Demo& demo) {
  const std::string stem = demo.path.stem().string();
  const auto cut = stem.find('_');
  return cut == std::string::npos ? "" : stem.substr(0, cut);
}

TuneResult tune(const Dataset& data, const Config& config, const TuneOptions& options) {
  TuneResult res;
  const Folds f = make_folds(data, config, options);
  res.folds = f.how;
  res.demos = f.demos.size();
  if (options.progress) {
    options.progress("  " + std::to_string(f.demos.size()) + " demos after outliers, " + f.how);
  }
  res.bbip = search(data, f, config, false, options, res, &res.bbip_cv_mse);
  res.bip = config.settings(true);
  res.bip_cv_mse = std::numeric_limits<double>::quiet_NaN();
  if (options.bip) res.bip = search(data, f, config, true, options, res, &res.bip_cv_mse);
  return res;
}

Config tuned_config(const Config& config, const TuneResult& result) {
  Config c = config;
  c.train = result.bbip;
  c.single_class_train = result.bip;
  c.defaulted.clear();
  return c;
}

std::string tune_table(const TuneResult& r) {
  std::string s = "| method | parameter | value | CV MSE | |\n|---|---|---|---|---|\n";
  for (const auto& t : r.trials) {
    const bool start = t.parameter == "start";
    s += "| " + t.method + " | " + (start ? "(the config's values)" : t.parameter) + " | " +
         (start ? "" : number(t.value)) + " | " + number(t.cv_mse) + " | " +
         (t.taken && !start ? "taken" : "") + " |\n";
  }
  return s;
}

namespace {

std::string summary(const char* method, const TrainSettings& s, double cv) {
  return std::string(method) + ": basis.count " + std::to_string(s.basis_count) + ", basis.width " +
         number(s.basis_width) + ", filter.measurement_noise_scale " +
         number(s.measurement_noise_scale) + ", filter.process_noise " + number(s.process_noise) +
         " (CV MSE " + number(cv) + ")";
}

}  // namespace

TuneResult tune_and_write(const Dataset& data, const Config& config, TuneOptions options,
                          const std::filesystem::path& out, const std::string& source) {
  const auto t0 = Clock::now();
  options.progress = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  TuneResult r = tune(data, config, options);
  const std::string table = tune_table(r);
  std::printf("\n%s\n", table.c_str());
  const std::string chosen = summary("B-BIP", r.bbip, r.bbip_cv_mse) + "\n" +
                             (options.bip ? summary("BIP", r.bip, r.bip_cv_mse) + "\n" : "");
  std::istringstream lines(chosen);
  for (std::string line; std::getline(lines, line);)
    std::printf("  %s\n", line.c_str());
  write_config(tuned_config(config, r), out,
               "bbip tune over " + source + ": " + r.folds + ", " + std::to_string(r.demos) +
                   " demos (docs/tuning.md, \"bbip tune\")\n" + chosen);
  std::ostringstream md;
  md << "# bbip tune over " << source << "\n\n"
     << r.folds << ", " << r.demos << " demos.\n\n"
     << table << "\n"
     << chosen;
  blob::write_file_atomically(out.string() + ".md", md.str());
  std::printf("wrote %s and %s.md in %.0f s\n", out.string().c_str(), out.string().c_str(),
              std::chrono::duration<double>(Clock::now() - t0).count());
  return r;
}

}  // namespace bbip::host
