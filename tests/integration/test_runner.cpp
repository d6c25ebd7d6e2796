// The batch runner through the CLI: reproducibility across thread counts, the cache, failure
// isolation, interruption, shards (DESIGN.md §3-§6, the batch-studies issue).
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "../test_support.hpp"
#include "ccflutter/io/result_file.hpp"

using ccflutter::testing::run_cli;
namespace fs = std::filesystem;

namespace {

int count_lines_with(const std::string& text, const std::string& word) {
  int n = 0;
  std::size_t pos = 0;
  while ((pos = text.find(word, pos)) != std::string::npos) {
    ++n;
    pos += word.size();
  }
  return n;
}

}  // namespace

TEST_CASE("a 24-case study is identical with -j 1 and -j 2", "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("threads");
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  auto r = run_cli("run tests/data/studies/sweep24.yaml -q --no-cache -j 1 -o " + a, 600);
  REQUIRE(r.exit_code == 0);
  r = run_cli("run tests/data/studies/sweep24.yaml -q --no-cache -j 2 -o " + b, 600);
  REQUIRE(r.exit_code == 0);
  r = run_cli("compare --rtol 0 --atol 0 " + a + " " + b);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // Root attributes created_utc and command_line (DESIGN §5) differ by construction; every
  // dataset and every other object must be bit-identical.
  const std::string h5diff = "h5diff --exclude-path /provenance --exclude-attribute / '" + a +
                             "' '" + b + "' > /dev/null";
  CHECK(std::system(h5diff.c_str()) == 0);
  const auto file = ccflutter::io::read_result_file(a);
  CHECK(file.cases.size() == 24);
  CHECK(file.complete);
  fs::remove_all(dir);
}

TEST_CASE("an unchanged rerun computes nothing, a changed value recomputes exactly its cases",
          "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("cache");
  const std::string cache = (dir / "cache").string(), out = (dir / "out.h5").string();
  const std::string study = "tests/data/studies/sweep24.yaml";
  auto r = run_cli("run " + study + " -q --cache " + cache + " -o " + out, 600);
  REQUIRE(r.exit_code == 0);
  r = run_cli("run " + study + " --dry-run --cache " + cache);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("24 cases: 0 to run, 24 cached") != std::string::npos);
  CHECK(count_lines_with(r.out, " CACHED\n") == 24);

  // Change one swept value (sweep 30 -> 35): its 8 cases get new ids and keys, the rest cached.
  const auto copy = dir / "sweep24.yaml";
  std::string text = ccflutter::testing::slurp(fs::path(CCFLUTTER_SOURCE_DIR) / study);
  text = std::regex_replace(text, std::regex(R"(\[-30, 0, 30\])"), "[-30, 0, 35]");
  text = std::regex_replace(text, std::regex(R"(\.\./\.\./\.\./configs)"),
                            std::string(CCFLUTTER_SOURCE_DIR) + "/configs");
  std::ofstream(copy) << text;
  r = run_cli("run '" + copy.string() + "' --dry-run --cache " + cache);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("24 cases: 8 to run, 16 cached") != std::string::npos);
  CHECK(count_lines_with(r.out, " NEW\n") == 8);
  const auto start = std::chrono::steady_clock::now();
  r = run_cli("run '" + copy.string() + "' --cache " + cache + " -o " + out, 600);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("24 cases: 8 computed, 16 cached, 0 failed") != std::string::npos);
  WARN("rerun with 8 of 24 cases changed took " << seconds << " s");

  // A value that is not part of the ids (the tail's lift slope, in the labelled zip): the 12
  // cases with a tail keep their ids under new keys, CHANGED.
  text = std::regex_replace(text, std::regex(R"(lift_slope: 6\.283185307)"), "lift_slope: 6.0");
  std::ofstream(copy) << text;
  r = run_cli("run '" + copy.string() + "' --dry-run --cache " + cache);
  CHECK(r.out.find("24 cases: 12 to run, 12 cached") != std::string::npos);
  CHECK(count_lines_with(r.out, " CHANGED\n") == 12);
  fs::remove_all(dir);
}

TEST_CASE("a failing case is marked, the others complete, exit code 1", "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("fails");
  const std::string out = (dir / "out.h5").string();
  const auto r = run_cli("run tests/data/runner/one_fails.yaml -q --cache " +
                         (dir / "cache").string() + " -o " + out, 300);
  CHECK(r.exit_code == 1);
  const auto file = ccflutter::io::read_result_file(out);
  REQUIRE(file.cases.size() == 4);
  for (const auto& c : file.cases) {
    INFO(c.id << ": " << c.result.message);
    if (c.id == "v40") {
      CHECK(c.result.status == ccflutter::stability::CaseStatus::Failed);
      CHECK(c.result.message.find("below 0.05") != std::string::npos);
    } else {
      CHECK(c.result.status == ccflutter::stability::CaseStatus::Ok);
    }
  }
  // Failed cases are never cached: a dry run wants to run exactly that one again.
  const auto dry = run_cli("run tests/data/runner/one_fails.yaml --dry-run --cache " +
                           (dir / "cache").string());
  CHECK(dry.out.find("4 cases: 1 to run, 3 cached") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("SIGINT keeps completed cases, the rerun computes only the rest", "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("sigint");
  const std::string cache = (dir / "cache").string(), out = (dir / "out.h5").string();
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    if (chdir(CCFLUTTER_SOURCE_DIR) != 0) _exit(99);
    execl(CCFLUTTER_EXECUTABLE, CCFLUTTER_EXECUTABLE, "run", "tests/data/runner/slow.yaml", "-q",
          "-j", "1", "--cache", cache.c_str(), "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(98);
  }
  // Wait for the first cached case, then interrupt.
  for (int i = 0; i < 600; ++i) {
    int entries = 0;
    if (fs::exists(cache))
      for (const auto& e : fs::directory_iterator(cache)) entries += e.path().extension() == ".h5";
    if (entries >= 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto file = ccflutter::io::read_result_file(out);
  CHECK_FALSE(file.complete);
  CHECK(file.cases.size() >= 1);
  CHECK(file.cases.size() < 12);
  const auto dry = run_cli("run tests/data/runner/slow.yaml --dry-run --cache " + cache);
  const std::string expected = "12 cases: " + std::to_string(12 - file.cases.size()) + " to run, " +
                               std::to_string(file.cases.size()) + " cached";
  INFO(dry.out);
  CHECK(dry.out.find(expected) != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("shards 0/3, 1/3, 2/3 merged equal the unsharded output", "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("shards");
  const std::string study = "tests/data/studies/sweep24.yaml";
  const std::string whole = (dir / "whole.h5").string();
  REQUIRE(run_cli("run " + study + " -q --no-cache -o " + whole, 600).exit_code == 0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const std::string s = (dir / ("s" + std::to_string(i) + ".h5")).string();
    REQUIRE(run_cli("run " + study + " -q --no-cache --shard " + std::to_string(i) + "/3 -o " + s,
                    600).exit_code == 0);
    shards += " " + s;
  }
  const std::string merged = (dir / "merged.h5").string();
  auto r = run_cli("merge " + merged + shards);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  r = run_cli("compare --rtol 0 --atol 0 " + whole + " " + merged);
  INFO(r.out);
  CHECK(r.exit_code == 0);
  const std::string h5diff = "h5diff --exclude-path /provenance --exclude-attribute / '" + whole +
                             "' '" + merged + "' > /dev/null";
  CHECK(std::system(h5diff.c_str()) == 0);
  fs::remove_all(dir);
}

TEST_CASE("compare reports a 1 % change of one stiffness", "[study][runner]") {
  const auto dir = ccflutter::testing::temp_dir("stiff");
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  const std::string base = "run configs/baseline.yaml -q --no-cache --set wing.elements=8 "
                           "--set 'wing.blowing={schedule: constant_pressure_ratio, cmu_mach2: 0.004}' ";
  REQUIRE(run_cli(base + "-o " + a, 300).exit_code == 0);
  REQUIRE(run_cli(base + "--set wing.EI=1.50894e+7 -o " + b, 300).exit_code == 0);
  const auto r = run_cli("compare " + a + " " + b);
  INFO(r.out);
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("difference") != std::string::npos);
  fs::remove_all(dir);
}
