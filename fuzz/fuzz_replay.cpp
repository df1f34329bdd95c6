// exoleg fuzzing: the replay program of the dev build. `exoleg_fuzz_replay HARNESS PATH...`
// runs the harness on every file (directories: every file in them, sorted); exit 0 when every
// contract held (a broken one aborts). ctest runs it on fuzz/corpus/HARNESS and
// fuzz/regressions/HARNESS, so every seed and every input a fuzzing run once broke stays a test.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "harness.hpp"
#include "io/bounded_read.hpp"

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
    // The tool's one way to read a file (src/io/bounded_read.hpp): a clear error, exit 2.
    std::string bytes;
    try {
      bytes = exoleg::cli::read_text_file(f.string(), "exoleg_fuzz_replay");
    } catch (const exoleg::cli::UsageError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    h(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: %zu inputs, every contract held\n", argv[1], files.size());
  return 0;
}
