// make_toy_dataset OUT CLASSES DEMOS OBSERVED CONTROLLED SEED [SWITCHING]
// (build-time tool for the tiny model and the evaluator's other-dimensions test).
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "toy_dataset.hpp"

int main(int argc, char** argv) {
  if (argc != 7 && argc != 8) {
    std::fprintf(
        stderr, "usage: make_toy_dataset OUT CLASSES DEMOS OBSERVED CONTROLLED SEED [SWITCHING]\n");
    return 2;
  }
  std::filesystem::remove_all(argv[1]);
  bbip::test::write_toy_dataset(argv[1], std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]),
                                std::atoi(argv[5]), static_cast<unsigned>(std::atoi(argv[6])),
                                argc == 8 ? std::atoi(argv[7]) : 0);
  return 0;
}
