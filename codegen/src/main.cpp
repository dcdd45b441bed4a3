// bbip-codegen <model.blob> --out DIR --name NAME: the build-time code generator (the same
// library as `bbip codegen`, without the host tools that link generated models).
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bbip/codegen/codegen.hpp"

int main(int argc, char** argv) {
  std::string blob, out, name;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else if (std::strcmp(argv[i], "--name") == 0 && i + 1 < argc) {
      name = argv[++i];
    } else if (blob.empty()) {
      blob = argv[i];
    } else {
      std::fprintf(stderr, "usage: bbip-codegen <model.blob> --out DIR --name NAME\n");
      return 2;
    }
  }
  if (blob.empty() || out.empty() || name.empty()) {
    std::fprintf(stderr, "usage: bbip-codegen <model.blob> --out DIR --name NAME\n");
    return 2;
  }
  try {
    std::ifstream in(blob, std::ios::binary);
    if (!in) throw std::runtime_error(blob + ": cannot open");
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                          std::istreambuf_iterator<char>()};
    bbip::codegen::write(
        bbip::codegen::generate(bytes, name, std::filesystem::path(blob).filename().string()), out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bbip-codegen: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
