// Hostile inputs: whatever the bytes, the CLI exits 2 within seconds with located messages; it
// never crashes, hangs or allocates the machine away (the hardening issue). The committed files
// are in tests/data/hostile/ (first lines `# expect: ...`); large and binary ones are made here.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../test_support.hpp"

using ccflutter::testing::RunResult;
using ccflutter::testing::run_cli;
using ccflutter::testing::slurp;
using ccflutter::testing::temp_dir;
using ccflutter::testing::write_bytes;

namespace fs = std::filesystem;

namespace {

constexpr int kTimeout = 10;  // seconds; run_cli kills the process after it (signal 9)

std::string quoted(const fs::path& p) {
  std::string out = "'";
  for (const char ch : p.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

/// Exit 2 by itself (no signal, not killed by the timeout), nothing on stdout, stderr not empty.
void check_rejected(const RunResult& r) {
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK_FALSE(r.err.empty());
}

/// Every line of stderr starts with `prefix` (the input file: the problems are located in it).
void check_every_line_names(const RunResult& r, const std::string& prefix) {
  for (const auto& line : lines_of(r.err)) {
    INFO(line);
    CHECK(line.rfind(prefix, 0) == 0);
  }
}

std::string random_bytes(std::size_t n, unsigned seed, bool allow_nul) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& ch : s) {
    auto b = static_cast<unsigned char>(rng() & 0xff);
    if (!allow_nul && b == 0) b = 0xff;
    ch = static_cast<char>(b);
  }
  return s;
}

}  // namespace

TEST_CASE("every committed hostile input exits 2 with its located messages", "[study][cli][hostile]") {
  const fs::path dir = fs::path(CCFLUTTER_SOURCE_DIR) / "tests/data/hostile";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string rel = "tests/data/hostile/" + entry.path().filename().string();
    std::vector<std::string> expected;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line) && line.rfind("# expect: ", 0) == 0;) {
      const std::string e = line.substr(10);
      // "12:5: key: ..." is located in this file; anything else is quoted whole (another file).
      expected.push_back(!e.empty() && std::isdigit(static_cast<unsigned char>(e[0]))
                             ? rel + ":" + e
                             : e);
    }
    REQUIRE_FALSE(expected.empty());
    for (const char* command : {"validate ", "run --dry-run --no-cache "}) {
      const auto r = run_cli(command + rel, kTimeout);
      INFO(command << rel << "\nstderr:\n" << r.err);
      check_rejected(r);
      for (const auto& e : expected) CHECK(r.err.find(e) != std::string::npos);
      check_every_line_names(r, "tests/data/hostile/");
    }
    ++count;
  }
  CHECK(count >= 50);
}

TEST_CASE("binary, empty, deep, huge and odd-named inputs exit 2 quickly", "[study][cli][hostile]") {
  const auto dir = temp_dir("hostile_made");
  struct Made {
    std::string name, bytes, expected;
  };
  std::string huge = "units: US\nmodel: cantilever\nflight:\n  velocity: [";
  for (int i = 0; huge.size() < (9u << 20); ++i) huge += std::to_string(60 + i) + ".5, ";
  huge += "61]\n";
  std::string long_scalar = "units: US\nmodel: " + std::string(1 << 20, 'x') + "\n";
  const std::vector<Made> made = {
      {"binary_with_nul.yaml", random_bytes(4096, 1, true), ": not a text file (contains NUL bytes)"},
      {"binary_no_nul.yaml", random_bytes(4096, 2, false), "binary_no_nul.yaml:"},
      {"empty.yaml", "", ":1:1: units: missing required key"},
      {"only_comment.yaml", "# a comment and nothing else\n", ":1:1: units: missing required key"},
      {"nested_lists.yaml", std::string(100000, '['), ":1:1: not valid YAML: nested too deeply"},
      {"nested_maps.yaml", [] {
         std::string s;
         for (int i = 0; i < 100000; ++i) s += "{a: ";
         return s;
       }(), ":1:1: not valid YAML: nested too deeply"},
      {"nested_block.yaml", [] {
         std::string s;
         for (int i = 0; i < 1000; ++i) s += std::string(2 * i, ' ') + "- \n";
         return s;
       }(), ": not valid YAML"},
      {"huge.yaml", huge, "is too large to be a config, study or airfoil table"},
      {"long_scalar.yaml", long_scalar, ":2:8: model: must be one of aircraft, cantilever, section"},
      {"crlf_and_bom.yaml", "\xef\xbb\xbfunits: US\r\nmodel: plane\r\n", ":2:8: model: must be one of"},
      {"odd name 'quoted' $HOME;(x) ä.yaml", "units: [", ":1:1: not valid YAML"},
  };
  for (const auto& m : made) {
    const fs::path path = dir / m.name;
    write_bytes(path, m.bytes);
    const auto r = run_cli("validate " + quoted(path), kTimeout);
    INFO(m.name << "\nstderr:\n" << r.err.substr(0, 2000));
    check_rejected(r);
    CHECK(r.err.find(m.expected) != std::string::npos);
    check_every_line_names(r, path.string());
    CHECK(r.err.size() < 20000);  // no echo of megabytes of input
  }
  const auto long_r = run_cli("validate " + quoted(dir / "long_scalar.yaml"), kTimeout);
  CHECK(long_r.err.find("(1048576 bytes)") != std::string::npos);  // shown cut, with its size
  fs::remove_all(dir);
}

TEST_CASE("a directory, a missing file and binary referenced files exit 2 naming them",
          "[study][cli][hostile]") {
  const auto dir = temp_dir("hostile_files");
  auto r = run_cli("validate " + quoted(dir), kTimeout);
  check_rejected(r);
  CHECK(r.err.find(dir.string() + ": cannot read '" + dir.string() + "': is a directory") !=
        std::string::npos);
  r = run_cli("run -q --no-cache " + quoted(dir), kTimeout);
  check_rejected(r);
  r = run_cli("validate /dev/zero", kTimeout);  // no size, no end: read up to the limit only
  check_rejected(r);
  CHECK(r.err.find("/dev/zero: '/dev/zero' is too large") != std::string::npos);
  r = run_cli("validate " + quoted(dir / "no such file.yaml"), kTimeout);
  check_rejected(r);
  CHECK(r.err.find("no such file.yaml: cannot open") != std::string::npos);

  // A binary airfoil table and a binary base file, named from a valid-looking config.
  write_bytes(dir / "table.yaml", random_bytes(2048, 3, true));
  write_bytes(dir / "base.yaml", random_bytes(2048, 4, true));
  const std::string baseline = std::string(CCFLUTTER_SOURCE_DIR) + "/configs/baseline.yaml";
  std::ofstream(dir / "uses_table.yaml")
      << "base: " << baseline << "\nwing: {airfoil: {file: table.yaml}}\n";
  std::ofstream(dir / "uses_base.yaml") << "study: s\nbase: [" << baseline << ", base.yaml]\n";
  r = run_cli("validate " + quoted(dir / "uses_table.yaml"), kTimeout);
  check_rejected(r);
  CHECK(r.err.find((dir / "table.yaml").string() + ": not a text file") != std::string::npos);
  r = run_cli("validate " + quoted(dir / "uses_base.yaml"), kTimeout);
  check_rejected(r);
  CHECK(r.err.find((dir / "base.yaml").string() + ": not a text file") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bad --set overrides exit 2 located at the override", "[study][cli][hostile]") {
  const struct {
    std::string set, expected;
  } cases[] = {
      {"'wing.chord=[1, 2'", "--set wing.chord=[1, 2:1:1: not valid YAML"},
      {"'wing.chord={a: 1'", "--set wing.chord={a: 1:"},
      {"'wing.chord=*nothing'", "the referenced anchor is not defined"},
      {"wing.chrod=3", "--set wing.chrod=3:1:1: wing.chrod: unknown key; did you mean 'chord'?"},
      {"colour=red", "--set colour=red:1:1: colour: unknown key"},
      {"wing.chord.x.y=3", "wing.chord: must be a number"},
      // baseline: "wing: must be a map of keys"; sweep24 (sweeps wing.sweep): "wing: the study sweeps"
      {"wing=3", "--set wing=3:1:1: wing: "},
      {"wing..chord=3", "--set: 'wing..chord=3': the key path 'wing..chord' has an empty part"},
      {".=3", "has an empty part"},
      {"=3", "--set: '=3' must have the form key.path=value"},
      {"units", "--set: 'units' must have the form key.path=value"},
      {"'units=[US, SI]'", "units: must be one of US, SI, got a list"},
      {"wing.elements=1e400", "wing.elements: must be a whole number"},
      {"flight.velocity.num=1000000000", "flight.velocity.num: must be between 1 and 1000000"},
  };
  for (const auto& c : cases) {
    for (const char* file : {"configs/baseline.yaml", "tests/data/studies/sweep24.yaml"}) {
      const auto r = run_cli(std::string("validate ") + file + " --set " + c.set, kTimeout);
      INFO(file << " --set " << c.set << "\nstderr:\n" << r.err);
      check_rejected(r);
      CHECK(r.err.find(c.expected) != std::string::npos);
    }
  }
}

TEST_CASE("summary, compare and merge of garbage or truncated HDF5 exit 2 naming the file",
          "[io][cli][hostile]") {
  const auto dir = temp_dir("hostile_h5");
  const fs::path good =
      fs::path(CCFLUTTER_SOURCE_DIR) / "tests/regression/baselines/reg_fig10_aircraft_sweep_at_cg.h5";
  const std::string bytes = slurp(good.string());
  REQUIRE(bytes.size() > 10000);
  std::vector<fs::path> bad;
  const auto add = [&](const std::string& name, const std::string& content) {
    write_bytes(dir / name, content);
    bad.push_back(dir / name);
  };
  add("empty.h5", "");
  add("text.h5", "just text\n");
  add("noise.h5", random_bytes(8192, 5, true));
  add("hdf5 magic only.h5", bytes.substr(0, 8));
  for (const std::size_t n : {std::size_t{512}, std::size_t{4096}, bytes.size() / 2, bytes.size() - 1})
    add("truncated_" + std::to_string(n) + ".h5", bytes.substr(0, n));
  fs::create_directories(dir / "folder.h5");
  bad.push_back(dir / "folder.h5");
  bad.push_back(dir / "missing.h5");

  for (const auto& p : bad) {
    const std::string q = quoted(p);
    for (const std::string& command :
         {"summary " + q, "summary --json " + q, "compare " + quoted(good) + " " + q,
          "compare " + q + " " + quoted(good), "merge " + quoted(dir / "merged.h5") + " " + q}) {
      const auto r = run_cli(command, kTimeout);
      INFO(command << "\nstderr:\n" << r.err);
      check_rejected(r);
      CHECK(r.err.find(p.string()) != std::string::npos);
    }
  }
  CHECK_FALSE(fs::exists(dir / "merged.h5"));

  // Flipped bytes in a file this build wrote: its seal (a SHA-256 of the file in the HDF5 user
  // block) refuses it before libhdf5 parses it (libhdf5 1.10 can crash on some such damage).
  const fs::path sealed = dir / "sealed.h5";
  REQUIRE(run_cli("run configs/baseline.yaml -q --no-cache --set 'flight.velocity=[100, 200]' -o " +
                      quoted(sealed),
                  60)
              .exit_code == 0);
  const std::string sealed_bytes = slurp(sealed.string());
  REQUIRE(sealed_bytes.rfind("ccflutter-sha256:", 0) == 0);
  std::mt19937 rng(11);
  for (int k = 0; k < 16; ++k) {
    std::string damaged = sealed_bytes;
    for (int i = 0; i < 1 + k % 8; ++i)
      damaged[512 + rng() % (damaged.size() - 512)] ^= static_cast<char>(1 + rng() % 255);
    const fs::path p = dir / ("flipped_" + std::to_string(k) + ".h5");
    write_bytes(p, damaged);
    const auto r = run_cli("summary --json " + quoted(p), kTimeout);
    INFO(p << "\nstderr:\n" << r.err);
    check_rejected(r);
    CHECK(r.err.find(p.string() + ": corrupted or truncated file: checksum") != std::string::npos);
  }
  write_bytes(dir / "sealed_truncated.h5", sealed_bytes.substr(0, sealed_bytes.size() - 1));
  const auto r = run_cli("compare " + quoted(sealed) + " " + quoted(dir / "sealed_truncated.h5"));
  check_rejected(r);
  CHECK(r.err.find("sealed_truncated.h5: corrupted or truncated file") != std::string::npos);
  // Unsealed files (the committed baselines predate the seal, or other programs' files) are
  // parsed by libhdf5 as they are: truncation is detected above, but some byte damage can crash
  // libhdf5 1.10 itself (H5HG_read), which no check of ours can prevent without the seal.
  fs::remove_all(dir);
}

TEST_CASE("an unusable output or cache path is an I/O error (exit 3) named before computing",
          "[study][cli][hostile]") {
  const auto dir = temp_dir("hostile_outputs");
  const std::string run = "run configs/baseline.yaml -q --set 'flight.velocity=[100, 200]' ";
  auto r = run_cli(run + "--no-cache -o " + quoted(dir), kTimeout);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("cannot write the result file '" + dir.string() + "': it is a directory") !=
        std::string::npos);
  r = run_cli(run + "--cache /dev/null -o " + quoted(dir / "out.h5"), kTimeout);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("cannot create the cache folder '/dev/null'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out.h5"));
  // Names longer than NAME_MAX: the I/O error names them (the fuzzer found libstdc++ throwing).
  const fs::path too_long = dir / std::string(300, 'n');
  r = run_cli(run + "--no-cache -o " + quoted(fs::path(too_long.string() + ".h5")), kTimeout);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("cannot write the result file '" + too_long.string() + ".h5': File name too long") !=
        std::string::npos);
  r = run_cli(run + "--cache " + quoted(too_long) + " -o " + quoted(dir / "out.h5"), kTimeout);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("cannot use the cache folder '" + too_long.string() + "': File name too long") !=
        std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  r = run_cli("airfoil /dev/zero --mach 0.3 --cmu 0", kTimeout);
  check_rejected(r);
  CHECK(r.err.find("'/dev/zero' is too large") != std::string::npos);
  fs::remove_all(dir);
}
