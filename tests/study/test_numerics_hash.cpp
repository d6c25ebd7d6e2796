// The numerics hash in every case key (docs/DESIGN.md §4, cmake/numerics_hash.cmake): the build's
// hash is the script's hash of the current numerics sources; changing one byte of any of them
// changes the hash, hence every case key, and a cache written under other numerics shows every
// case as CHANGED in `run --dry-run`.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "../test_support.hpp"
#include "ccflutter/core/version.hpp"
#include "ccflutter/study/case_key.hpp"
#include "ccflutter/study/runner.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;
using ccflutter::testing::run_cli;
using ccflutter::testing::slurp;
namespace fs = std::filesystem;

namespace {

struct Manifest {
  std::string text, toolchain;
  std::vector<std::string> files;  ///< relative to the source folder
};

Manifest build_manifest() {
  Manifest m;
  m.text = slurp(CCFLUTTER_NUMERICS_MANIFEST);
  std::istringstream in(m.text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("toolchain ", 0) == 0) m.toolchain = line.substr(10);
    else if (line.size() > 66 && line[64] == ' ') m.files.push_back(line.substr(66));
  }
  return m;
}

/// The hash cmake/numerics_hash.cmake computes for the sources under `root`.
std::string script_hash(const fs::path& root, const std::string& toolchain, const fs::path& out) {
  const std::string cmd = std::string("'") + CCFLUTTER_CMAKE_COMMAND + "' -DROOT='" + root.string() +
                          "' '-DTOOLCHAIN=" + toolchain + "' -DHASH_FILE='" + out.string() +
                          "' -P '" CCFLUTTER_SOURCE_DIR "/cmake/numerics_hash.cmake'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::string h = slurp(out.string());
  while (!h.empty() && h.back() == '\n') h.pop_back();
  return h;
}

}  // namespace

TEST_CASE("the build's numerics hash is the script's hash of the current sources", "[study][key]") {
  const Manifest m = build_manifest();
  REQUIRE(m.files.size() > 40);
  CHECK(sha256_hex(m.text) == numerics_hash());  // the manifest is what was hashed
  // every folder and file of cmake/numerics_sources.cmake is in it
  for (const char* f : {"src/aero/strip.cpp", "src/stability/tracking.cpp", "src/structure/modes.cpp",
                        "src/core/atmosphere.cpp", "include/ccflutter/stability/case_definition.hpp",
                        "src/study/config.cpp", "src/study/value.cpp"})
    CHECK(std::count(m.files.begin(), m.files.end(), f) == 1);
  for (const char* f : {"src/study/runner.cpp", "src/io/result_file.cpp", "src/cli/cmd_run.cpp"})
    CHECK(std::count(m.files.begin(), m.files.end(), f) == 0);
  const auto dir = ccflutter::testing::temp_dir("numerics_now");
  // not stale: the sources as they are now give the compiled-in hash
  CHECK(script_hash(CCFLUTTER_SOURCE_DIR, m.toolchain, dir / "hash") == numerics_hash());
  fs::remove_all(dir);
}

TEST_CASE("one changed byte in any numerics source changes the hash and every case key",
          "[study][key]") {
  const Manifest m = build_manifest();
  const auto dir = ccflutter::testing::temp_dir("numerics_copy");
  const fs::path copy = dir / "src";
  for (const auto& f : m.files) {
    fs::create_directories((copy / f).parent_path());
    fs::copy_file(fs::path(CCFLUTTER_SOURCE_DIR) / f, copy / f);
  }
  const std::string original = script_hash(copy, m.toolchain, dir / "hash");
  REQUIRE(original == numerics_hash());

  std::set<std::string> hashes{original};
  std::string changed_hash;
  for (const auto& f : m.files) {
    const fs::path path = copy / f;
    const std::string bytes = slurp(path.string());
    REQUIRE(!bytes.empty());
    std::string edited = bytes;
    edited.back() = edited.back() == ' ' ? '\t' : ' ';  // one byte, as an edit of a comment would
    ccflutter::testing::write_bytes(path, edited);
    const std::string h = script_hash(copy, m.toolchain, dir / "hash");
    INFO(f);
    CHECK(hashes.insert(h).second);  // new, and unlike every other single-byte change
    if (changed_hash.empty()) changed_hash = h;
    ccflutter::testing::write_bytes(path, bytes);
  }
  CHECK(script_hash(copy, m.toolchain, dir / "hash") == original);  // restored
  // another toolchain is other numerics too
  CHECK(script_hash(copy, m.toolchain + " -ffast-math", dir / "hash") != original);

  // every case key follows the hash
  InputCache cache;
  const auto cases = load_study(ccflutter::testing::study_file("sweep24.yaml")).cases;
  REQUIRE(cases.size() == 24);
  for (const auto& c : cases) CHECK(case_key(c.tree, cache, changed_hash) != case_key(c.tree, cache));
  fs::remove_all(dir);
}

TEST_CASE("a cache written under other numerics shows every case CHANGED in --dry-run",
          "[study][key][runner]") {
  const auto dir = ccflutter::testing::temp_dir("numerics_changed");
  const std::string study_path = ccflutter::testing::write_file(
      dir / "tiny.yaml",
      "study: tiny_numerics\nbase: " CCFLUTTER_SOURCE_DIR "/configs/baseline.yaml\n"
      "set: {model: cantilever, wing.elements: 4, analysis.elastic_modes: 2,\n"
      "      flight.velocity: {start: 100, stop: 300, num: 3}}\n"
      "sweep: {product: {wing.sweep: [0, 20, 40]}}\n");
  // A run by a build whose numerics differ by one byte (its hash, from the script) ...
  const Manifest m = build_manifest();
  const fs::path copy = dir / "src";
  for (const auto& f : m.files) {
    fs::create_directories((copy / f).parent_path());
    fs::copy_file(fs::path(CCFLUTTER_SOURCE_DIR) / f, copy / f);
  }
  std::ofstream(copy / "src/aero/strip.cpp", std::ios::app) << "\n";
  const std::string other = script_hash(copy, m.toolchain, dir / "hash");
  REQUIRE(other != numerics_hash());
  InputCache cache;
  const LoadedStudy loaded = load_and_validate(study_path, {}, cache);
  RunOptions o;
  o.cache_dir = (dir / "cache").string();
  o.output = (dir / "old.h5").string();
  o.numerics = other;
  const std::atomic<bool> stop{false};
  const auto report = run_study(loaded, plan_study(loaded, o, cache), o, stop, RunObserver{});
  REQUIRE(report.computed == 3);
  // ... is cached under other keys: this build recomputes every case.
  const auto r = run_cli("run '" + study_path + "' --dry-run --cache '" + o.cache_dir + "'");
  CHECK(r.exit_code == 0);
  int changed = 0;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) changed += line.size() > 8 && line.substr(line.size() - 8) == " CHANGED";
  CHECK(changed == 3);
  CHECK(r.out.find("3 cases: 3 to run, 0 cached") != std::string::npos);
  // and the same study under the same numerics is cached
  o.numerics = "";
  const auto again = run_study(loaded, plan_study(loaded, o, cache), o, stop, RunObserver{});
  CHECK(again.computed == 3);
  const auto cached = run_cli("run '" + study_path + "' --dry-run --cache '" + o.cache_dir + "'");
  CHECK(cached.out.find("3 cases: 0 to run, 3 cached") != std::string::npos);
  fs::remove_all(dir);
}
