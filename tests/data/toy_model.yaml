# The tiny model of the runtime tests: 2 classes, 2 observed and 3 controlled DoFs, 5 basis
# functions (nothing in bbip may assume the hug's names or counts).
dataset:
  observed: [o0, o1]
  controlled: [c0, c1, c2]
basis: {count: 5, width: 0.03}
filter: {measurement_noise_scale: 30.0}
