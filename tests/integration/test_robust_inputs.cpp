// Robustness, kind 4: silent wrong answers (the robustness issue). An unknown key is an error
// whatever its value (tests/data/hostile: unknown_key_null, decimal_comma, study_set_null_unknown,
// study_swept_null_unknown, config_dotted_null); --set on a swept key is an error; merge refuses
// shards whose resolved cases differ; the input is read once and what was read is what is
// stored; numbers out of range in any option are exit 2.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"
#include "robust_support.hpp"

using namespace ccflutter::testing;
namespace fs = std::filesystem;

namespace {


void check_invalid(const RunResult& r, const std::string& message) {
  INFO("stderr:\n" << r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find(message) != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
}

}  // namespace

TEST_CASE("a --set on a swept key is refused, located at the override and at the sweep",
          "[robust][inputs]") {
  // The example: every case ran at 5 while ids, /study/wing.sweep and summary showed the sweep.
  const std::vector<std::string> sets = {"wing.sweep=5", "wing={sweep: 5, chord: 3}",
                                         "wing.sweep.deep=1"};
  for (const auto& set : sets)
    for (const char* command : {"run", "validate", "modes"}) {
      std::vector<std::string> args = {command, kCheap, "--set", set};
      if (std::string(command) == "run") args.insert(args.end(), {"--dry-run", "--no-cache"});
      const auto r = launch(args, 60);
      INFO(command << " --set " << set);
      check_invalid(r, "--set " + set + ":1:1: ");
      CHECK(r.err.find("the study sweeps 'wing.sweep' (" + kRepo + "/tests/data/robust/cheap.yaml:10:5)") !=
            std::string::npos);
      CHECK(r.out.empty());
    }
  // --set beside the sweep is fine, and so is a key merely starting with the same letters
  const auto r = launch({"validate", kCheap, "--set", "wing.chord=3.5", "--set", "flight.alpha=4"});
  CHECK(r.exit_code == 0);
  // a null override of a key that does not exist is an unknown key (it used to vanish)
  check_invalid(launch({"validate", kCheap, "--set", "colour=~"}), "--set colour=~:1:1: colour: unknown key");
  check_invalid(launch({"validate", kRepo + "/configs/baseline.yaml", "--set", "wing.chrod=~"}),
                "wing.chrod: unknown key (with no value, which would remove a key: there is no "
                "such key); did you mean 'chord'?");
}

TEST_CASE("merge refuses shards run with other overrides or inputs", "[robust][inputs]") {
  const auto dir = temp_dir("robust_merge_inputs");
  const auto shard = [&](const std::string& name, const std::vector<std::string>& extra,
                         const std::string& study, const std::string& index) {
    std::vector<std::string> args = {"run", study, "-q", "--no-cache", "--shard", index + "/2", "-o",
                                     (dir / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    REQUIRE(launch(args, 120).exit_code == 0);
    return (dir / name).string();
  };
  const std::string a0 = shard("a0.h5", {}, kCheap, "0");
  const std::string a1 = shard("a1.h5", {}, kCheap, "1");
  // The example: shards run with different --set overrides were joined and called complete.
  const std::string b1 = shard("b1.h5", {"--set", "wing.chord=3.5"}, kCheap, "1");
  // A base file changed between the shards' runs (same study file, other resolved cases).
  fs::copy_file(kRepo + "/configs/baseline.yaml", dir / "baseline.yaml");
  fs::create_directories(dir / "airfoils");
  fs::copy_file(kRepo + "/configs/airfoils/cc17_representative.yaml",
                dir / "airfoils/cc17_representative.yaml");
  std::string text = slurp(kCheap);
  text.replace(text.find("../../../configs/baseline.yaml"), 30, "baseline.yaml");
  write_bytes(dir / "local.yaml", text);
  const std::string c0 = shard("c0.h5", {}, (dir / "local.yaml").string(), "0");
  std::string base = slurp((dir / "baseline.yaml").string());
  base.replace(base.find("chord: 3"), 8, "chord: 3.25");
  write_bytes(dir / "baseline.yaml", base);
  const std::string c1 = shard("c1.h5", {}, (dir / "local.yaml").string(), "1");

  auto r = launch({"merge", (dir / "ok.h5").string(), a0, a1});
  CHECK(r.exit_code == 0);
  CHECK(ccflutter::io::read_result_file((dir / "ok.h5").string()).complete);
  for (const auto& [first, second] : {std::pair{a0, b1}, std::pair{c0, c1}}) {
    r = launch({"merge", (dir / "bad.h5").string(), first, second});
    INFO(first << " + " << second);
    check_invalid(r, second + ": its cases differ from those of '" + first + "' (study_key ");
    CHECK_FALSE(fs::exists(dir / "bad.h5"));
  }
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("search studies: --set on the searched key is refused, merge refuses shards run with "
          "other overrides",
          "[robust][inputs]") {
  const std::string search = kRepo + "/tests/data/robust/search_cheap.yaml";
  // The search sets fuselage.pitch_inertia in every evaluation: a --set of it (or of the map
  // holding it) would be silently ignored.
  for (const std::string set : {"fuselage.pitch_inertia=5000", "fuselage={pitch_inertia: 5000}"})
    for (const char* command : {"run", "validate"}) {
      std::vector<std::string> args = {command, search, "--set", set};
      if (std::string(command) == "run") args.insert(args.end(), {"--dry-run", "--no-cache"});
      const auto r = launch(args, 60);
      INFO(command << " --set " << set);
      check_invalid(r, "--set " + set + ":1:1: ");
      CHECK(r.err.find("the study searches 'fuselage.pitch_inertia' (" + search + ":16:14)") !=
            std::string::npos);
    }
  // ... as is a --set on its swept key; beside them, a --set is fine
  check_invalid(launch({"validate", search, "--set", "wing.sweep=40"}), "the study sweeps 'wing.sweep'");
  CHECK(launch({"validate", search, "--set", "fuselage.mass=20"}).exit_code == 0);

  // Shards of one search run with different overrides hold different cases: merge refuses them.
  const auto dir = temp_dir("robust_search_merge");
  const auto shard = [&](const std::string& name, const std::string& index,
                         const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"run", search, "-q", "--no-cache", "--shard", index + "/2",
                                     "-o", (dir / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    REQUIRE(launch(args, 120).exit_code == 0);
    return (dir / name).string();
  };
  const std::string a0 = shard("a0.h5", "0", {}), a1 = shard("a1.h5", "1", {});
  const std::string b1 = shard("b1.h5", "1", {"--set", "wing.chord=3.5"});
  CHECK(launch({"merge", (dir / "ok.h5").string(), a0, a1}).exit_code == 0);
  const auto r = launch({"merge", (dir / "bad.h5").string(), a0, b1});
  check_invalid(r, b1 + ": its cases differ from those of '" + a0 + "' (study_key ");
  CHECK_FALSE(fs::exists(dir / "bad.h5"));
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("a study read from standard input is read once and stored verbatim", "[robust][inputs]") {
  const auto dir = temp_dir("robust_stdin");
  const std::string study = "study: piped\nbase: " + kRepo +
                            "/configs/baseline.yaml\nset: {wing.elements: 4, analysis.elastic_modes: 2, "
                            "flight.velocity: [100, 200]}\n# a comment kept verbatim\n";
  write_bytes(dir / "piped.yaml", study);
  for (const std::string& input : {std::string("/dev/stdin"), std::string("/proc/self/fd/0")}) {
    Launch l;
    l.args = {"run", input, "-q", "--no-cache", "-o", (dir / "out.h5").string()};
    l.stdin_path = (dir / "piped.yaml").string();
    const auto r = launch(l, 120);
    INFO(input << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
    const auto file = ccflutter::io::read_result_file((dir / "out.h5").string());
    CHECK(file.study_yaml == study);  // the example: it used to be empty (read twice)
    CHECK(file.study_name == "piped");
    CHECK(file.cases.size() == 1);
  }
  fs::remove_all(dir);
}

TEST_CASE("numbers out of range in any option are exit 2 naming the option", "[robust][inputs]") {
  const std::string result = kRepo + "/tests/regression/baselines/reg_fig10_aircraft_sweep_at_cg.h5";
  const std::string table = kRepo + "/configs/airfoils/cc17_representative.yaml";
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      // the example: an internal error (exit 3) before
      {{"run", kCheap, "--dry-run", "--shard", "99999999999/1"}, "--shard: '99999999999/1' must be I/N"},
      {{"run", kCheap, "--dry-run", "--shard", "1/0"}, "--shard: '1/0': need 0 <= I < N"},
      {{"run", kCheap, "--dry-run", "--shard", "2/2"}, "--shard: '2/2': need 0 <= I < N"},
      {{"run", kCheap, "--dry-run", "--shard", "-1/2"}, "--shard: '-1/2' must be I/N"},
      {{"run", kCheap, "--dry-run", "--shard", "0/1000001"}, "need 0 <= I < N <= 100000"},
      {{"run", kCheap, "--dry-run", "--shard", "1/2/3"}, "must be I/N"},
      {{"run", kCheap, "--dry-run", "-j", "100000"}, "--threads: Value 100000 not in range 0 to 1024"},
      {{"run", kCheap, "--dry-run", "-j", "99999999999"}, "--threads"},
      {{"run", kCheap, "--dry-run", "-j", "-3"}, "--threads: Value -3 not in range 0 to 1024"},
      {{"compare", result, result, "--rtol", "nan"}, "--rtol"},
      {{"compare", result, result, "--rtol", "-1"}, "--rtol"},
      {{"compare", result, result, "--atol", "1e400"}, "--atol"},
      {{"compare", result, result, "--atol", "inf"}, "--atol"},
      {{"airfoil", table, "--mach", "1e400", "--cmu", "0"}, "--mach"},
      {{"airfoil", table, "--mach", "0.3", "--cmu", "nan"}, "--cmu"},
      {{"aero", "--model", "wagner", "--mach", "0", "--lift-slope", "6.28", "--aero-center", "0.25",
        "--k", "1e400"},
       "--k"},
  };
  for (const auto& c : cases) {
    const auto r = launch(c.args, 60);
    INFO(c.args[0] << " ... " << c.args[c.args.size() - 1]);
    check_invalid(r, c.message);
  }
}
