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

robot:
  # Relative paths are resolved against this file's folder.
  urdf: ../robots/bbip_dual_arm/robot.urdf
  chains:
    - {root: base, tip: left_gripper}
    - {root: base, tip: right_gripper}
