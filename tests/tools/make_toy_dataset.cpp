// make_toy_dataset OUT CLASSES DEMOS OBSERVED CONTROLLED SEED (build-time tool for the tiny model).
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "toy_dataset.hpp"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: make_toy_dataset OUT CLASSES DEMOS OBSERVED CONTROLLED SEED\n");
    return 2;
  }
  std::filesystem::remove_all(argv[1]);
  bbip::test::write_toy_dataset(argv[1], std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]),
                                std::atoi(argv[5]), static_cast<unsigned>(std::atoi(argv[6])));
  return 0;
}
