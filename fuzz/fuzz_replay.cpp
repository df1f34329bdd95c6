// exoleg fuzzing: the replay program of the dev build. `exoleg_fuzz_replay HARNESS PATH...`
// runs the harness on every file (directories: every file in them, sorted); exit 0 when every
// contract held (a broken one aborts). ctest runs it on fuzz/corpus/HARNESS and
// fuzz/regressions/HARNESS, so every seed and every input a fuzzing run once broke stays a test.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const exoleg::fuzz::Harness h = argc < 3 ? nullptr : exoleg::fuzz::find_harness(argv[1]);
  if (h == nullptr) {
    std::fprintf(stderr, "usage: exoleg_fuzz_replay HARNESS PATH...; harnesses: %s\n",
                 exoleg::fuzz::harness_names().c_str());
    return 2;
  }
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "exoleg_fuzz_replay: no input files\n");
    return 2;
  }
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "exoleg_fuzz_replay: cannot open %s\n", f.string().c_str());
      return 2;
    }
    // Read through rdbuf(): GCC 12 at -O3 flags the istreambuf_iterator constructor of a string
    // with -Wnull-dereference inside libstdc++ (a false positive that broke the release preset).
    // An empty file leaves `content` empty (and its failbit set, which is not an error here).
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) {
      std::fprintf(stderr, "exoleg_fuzz_replay: cannot read %s\n", f.string().c_str());
      return 2;
    }
    const std::string bytes = content.str();
    h(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: %zu inputs, every contract held\n", argv[1], files.size());
  return 0;
}
