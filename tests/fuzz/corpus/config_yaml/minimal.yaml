dataset:
  observed: [a, b]
  controlled: [c]
