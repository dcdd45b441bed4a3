dataset: [1, 2
