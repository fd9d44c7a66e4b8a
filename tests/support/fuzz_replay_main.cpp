// SPDX-License-Identifier: BSD-3-Clause
// Replay driver for fuzz targets outside the libFuzzer build: runs LLVMFuzzerTestOneInput once
// on every file named on the command line or found (recursively) in a named directory, so the
// committed seed corpora (and crash reproducers added to them) are regression tests in every
// build. Arguments starting with '-' (libFuzzer flags) are ignored. Exit 1 if no input found.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size);

namespace {

bool run_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "fuzz replay: cannot read %s\n", p.c_str());
    return false;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)),
                                std::istreambuf_iterator<char>());
  // A copy in its own allocation of exactly the input's size (as libFuzzer does), so reads
  // past the end are caught by a sanitizer if one is linked.
  std::vector<uint8_t> data(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (!arg.empty() && arg[0] == '-') continue;
    const std::filesystem::path p(arg);
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p, ec)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) inputs += run_file(f) ? 1 : 0;
    } else {
      if (!run_file(p)) return 1;
      ++inputs;
    }
  }
  std::printf("fuzz replay: %ld inputs run\n", inputs);
  return inputs > 0 ? 0 : 1;
}
