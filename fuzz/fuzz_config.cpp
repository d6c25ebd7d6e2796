// libFuzzer target of the config loader (the hardening issue): any bytes go through
// parse_yaml + parse_case_config, and, written to a file, through load_study + validation of
// every case (base chains, --set-free sweeps). Invalid input must end in InputError (IoError for
// an unreadable file); a crash, a sanitizer report, a hang or any other exception is a finding.
//
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCCFLUTTER_FUZZ=ON
//   cmake --build build-fuzz --target fuzz_config
//   build-fuzz/fuzz_config -max_total_time=60 fuzz/corpus    (scripts/ci_hardening.sh fuzz)
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ccflutter/core/error.hpp"
#include "ccflutter/study/config.hpp"
#include "ccflutter/study/loader.hpp"
#include "ccflutter/study/study.hpp"
#include "ccflutter/study/value.hpp"

namespace fs = std::filesystem;
using namespace ccflutter;

namespace {

// Cases validated per input: a study at the case limit (study::kMaxCases) is valid but takes
// far longer than a fuzzing iteration should; its expansion alone is still exercised.
constexpr std::size_t kMaxValidatedCases = 64;

// Shared by all inputs, as by all cases of one study: the seeds' 380 kB CC17 airfoil table is
// parsed once, not once per input (it would cost most of every iteration).
study::InputCache& cache() {
  static study::InputCache c = [] {
    ::setenv("CCFLUTTER_TABLE_CACHE", "", 1);  // no parsed-table cache files from fuzzing
    return study::InputCache();
  }();
  return c;
}

// <tmp>/a/b/c/input.yaml, with configs/ linked at every level above it, so that the seeds'
// `base: ../configs/...` and `base: ../../../configs/...` resolve to the real configs.
std::string input_path() {
  static const std::string path = [] {
    const fs::path root = fs::temp_directory_path() / ("ccflutter_fuzz_" + std::to_string(::getpid()));
    const fs::path leaf = root / "a" / "b" / "c";
    fs::create_directories(leaf);
    for (fs::path p = leaf; p != root; p = p.parent_path()) {
      std::error_code ec;
      fs::create_directory_symlink(fs::path(CCFLUTTER_SOURCE_DIR) / "configs",
                                   p.parent_path() / "configs", ec);
    }
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("ccflutter_fuzz_" + std::to_string(::getpid())), ec);
    });
    return (leaf / "input.yaml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  // The tree and one case, straight from memory.
  try {
    const study::Value tree = study::parse_yaml(text, "fuzz.yaml");
    (void)study::parse_case_config(tree, cache());
    (void)study::canonical(tree);
    (void)study::to_yaml(tree);
  } catch (const InputError&) {
  }

  // The same bytes as a file: a config or a study, with its bases and sweeps.
  const std::string path = input_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  try {
    const study::Study s = study::load_study(path);
    if (s.cases.size() <= kMaxValidatedCases) (void)study::load_and_validate(path, {}, cache());
  } catch (const InputError&) {
  } catch (const IoError&) {
  }
  return 0;
}
