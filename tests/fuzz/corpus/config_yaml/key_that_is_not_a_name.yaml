# Default model configuration for the simulated hug dataset (bbip synth).
# Column names refer to the dataset CSV headers; nothing in bbip assumes these names or counts.
dataset:
  # The person, seen by motion capture (robot base frame, metres).
  observed: [head_x, head_y, head_z,
             left_wrist_x, left_wrist_y, left_wrist_z,
             right_wrist_x, right_wrist_y, right_wrist_z]
  # The robot's joints, named as in the robot's URDF (radians).
  controlled: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2,
               right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
  units: {observed: m, controlled: rad}   # for the reports

robot:
  # Relative paths are resolved against this file's folder.
  urdf: ../robots/bbip_dual_arm/robot.urdf
  chains:
    - {root: base, tip: left_gripper}
    - {root: base, tip: right_gripper}

safety:
  # The gate between the filter and the joints (docs/safety.md). Joint position and velocity
  # limits come from the URDF; capsules from its collision cylinders, spheres and boxes.
  margin_m: 0.02               # clearance every checked capsule pair keeps
  time_to_full_speed_s: 0.25   # acceleration limit = velocity limit / this
  gjk_iterations: 64           # libccd's iteration bound per pair (not converging = collision)
  keepout:                     # a sphere around the person's head the arms stay out of
    centre: [head_x, head_y, head_z]
    radius_m: 0.02

basis:
  count: 9          # Gaussian basis functions per DoF (centres linspace(0, 1.01, count))
  width: 0.012      #  least squares (Phi is ill-conditioned)

filter:
  phase_prior_variance: 1.0e-4
  process_noise: 1.0e-7        # q of the phase/phase-velocity process noise, dt = one tick
  # R = scale * mean squared basis-fit residual per observed DoF. The raw residual (a few mm) is
  # correlated over many frames, so taking it as independent per-frame noise makes the filter
  # trust one frame far too much and collapse its phase. 300 was chosen on the non-switching
?  # validation split, for B-BIP and BIP alike (scan over 30, 100, 300, 1000; docs/tuning.md),
  # never on the switching test demos.
  measurement_noise_scale: 300.0
  tick_rate_hz: 120.0          # the firmware's tick; the demos may be recorded at any rate

training:
  ensemble_capacity: 0         # members per class; 0 = one per training demo
  split_seed: 1
  validation_fraction: 0.2
  outlier_sigma: 4.0           # drop demos leavinrist_x, rit model configuration e phase
