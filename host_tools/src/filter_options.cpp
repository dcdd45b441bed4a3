#include "bbip/host/filter_options.hpp"

#include <CLI/CLI.hpp>

namespace bbip::host {

namespace {

// The name of an evidence on the command line.
const char* evidence_name(fw::ClassEvidence e) {
  return e == fw::ClassEvidence::kLda ? "lda" : "prior";
}

}  // namespace

void add_filter_options(CLI::App& cmd, fw::ControllerConfig& config) {
  fw::FilterConfig& fc = config.filter;
  cmd.add_option("--lookahead", fc.phase_lookahead_ticks,
                 "phase look-ahead in ticks (actuator latency)")
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--class-evidence",
         [&fc](const std::string& v) {
           fc.class_evidence = v == evidence_name(fw::ClassEvidence::kLda)
                                   ? fw::ClassEvidence::kLda
                                   : fw::ClassEvidence::kPriorPredictive;
         },
         "class posterior of a frame: prior (default; each class's training demos at its "
         "members' current phases) or lda (the paper's per-frame LDA)")
      ->transform(CLI::IsMember({evidence_name(fw::ClassEvidence::kPriorPredictive),
                                 evidence_name(fw::ClassEvidence::kLda)},
                                CLI::ignore_case))  // "LDA" becomes "lda"
      ->default_str(evidence_name(fc.class_evidence));
  cmd.add_option("--seed", fc.seed, "filter noise seed")->capture_default_str();
  cmd.add_option("--class-smoothing", fc.class_smoothing_ticks,
                 "time constant in ticks of a low-pass on the class probabilities (0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1200.0f));
  cmd.add_option("--class-blends", fc.class_blend_levels,
                 "blends per class pair among the prior predictive's hypotheses (0 = pure "
                 "classes only)")
      ->capture_default_str()
      ->check(CLI::Range(0, fw::kMaxClassBlendLevels));
  cmd.add_option("--evidence-lookahead", fc.evidence_lookahead_ticks,
                 "the prior predictive reads the frame this many ticks ahead, by the slope of the "
                 "last frames, against the demos extrapolated alike (0 = the frame itself)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 240.0f));
  cmd.add_option("--evidence-slope-frames", fc.evidence_slope_frames,
                 "frames in that slope (least squares)")
      ->capture_default_str()
      ->check(CLI::Range(2, fw::kMaxSlopeFrames));
  cmd.add_option("--max-observation", config.input.max_abs_observation,
                 "an observed value beyond +-this (m) is rejected as implausible")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--max-marker-speed", config.input.max_marker_speed,
                 "an observed value that moved faster than this (m/s) since the last one used is "
                 "rejected as implausible (0 = no speed check)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

}  // namespace bbip::host
