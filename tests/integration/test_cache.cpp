// The run cache under damage, concurrency and SIGKILL (the hardening issue): a damaged entry is
// recomputed with a warning naming it, two runs may share a cache, and a killed run never leaves
// a partial file under a final name; the next run resumes and ends identical to an uninterrupted
// one (DESIGN.md §5: files are written to a temporary name and renamed when complete).
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <thread>
#include <vector>

#include "../test_support.hpp"
#include "ccflutter/io/result_file.hpp"

using ccflutter::testing::run_cli;
using ccflutter::testing::slurp;
using ccflutter::testing::temp_dir;
using ccflutter::testing::write_bytes;
namespace fs = std::filesystem;

namespace {

const std::regex kTemporary(R"(.+\.tmp\.[0-9]+)");

std::vector<fs::path> entries_of(const fs::path& cache) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(cache))
    if (e.path().extension() == ".h5") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// `ccflutter run ARGS...` started in the background from the source directory.
pid_t start_run(const std::vector<std::string>& args) {
  const pid_t child = fork();
  if (child == 0) {
    if (chdir(CCFLUTTER_SOURCE_DIR) != 0) _exit(99);
    std::vector<char*> argv{const_cast<char*>(CCFLUTTER_EXECUTABLE), const_cast<char*>("run")};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(CCFLUTTER_EXECUTABLE, argv.data());
    _exit(98);
  }
  return child;
}

int wait_exit_code(pid_t child) {
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// A and B hold the same results: compare without tolerance, and h5diff of every dataset and
/// every attribute but the root's (created_utc, command_line differ by construction).
void check_identical(const std::string& a, const std::string& b) {
  const auto r = run_cli("compare --rtol 0 --atol 0 '" + a + "' '" + b + "'");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  const std::string h5diff = "h5diff --exclude-path /provenance --exclude-attribute / '" + a +
                             "' '" + b + "' > /dev/null";
  CHECK(std::system(h5diff.c_str()) == 0);
}

/// Every file of the cache under a final name reads (entries with their checksum); temporaries
/// of killed runs may remain. Returns how many entries there are.
int check_cache_readable(const fs::path& cache) {
  int entries = 0;
  if (!fs::exists(cache)) return 0;
  for (const auto& e : fs::directory_iterator(cache)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, kTemporary) || name == "manifests") continue;
    INFO(e.path());
    REQUIRE(e.path().extension() == ".h5");
    CHECK_NOTHROW(ccflutter::io::read_case_entry(e.path().string()));
    ++entries;
  }
  if (fs::exists(cache / "manifests"))
    for (const auto& e : fs::directory_iterator(cache / "manifests")) {
      const std::string name = e.path().filename().string();
      if (std::regex_match(name, kTemporary) || e.path().extension() == ".lock") continue;
      INFO(e.path());
      CHECK(e.path().extension() == ".tsv");
      std::ifstream in(e.path());
      for (std::string line; std::getline(in, line);) CHECK(line.find('\t') != std::string::npos);
    }
  return entries;
}

}  // namespace

TEST_CASE("damaged cache entries are recomputed with a warning naming them, output identical",
          "[study][runner][cache]") {
  const auto dir = temp_dir("cache_damage");
  const fs::path cache = dir / "cache";
  const std::string study = "tests/data/studies/sweep24.yaml";
  const std::string first = (dir / "first.h5").string(), second = (dir / "second.h5").string();
  auto r = run_cli("run " + study + " -q --cache '" + cache.string() + "' -o " + first, 600);
  REQUIRE(r.exit_code == 0);
  const auto entries = entries_of(cache);
  REQUIRE(entries.size() == 24);

  // 0: bytes flipped in the middle; 1: truncated; 2: a foreign HDF5 file (h5py); 3: a result
  // file; 4: another case's valid entry; 5: empty.
  std::string bytes = slurp(entries[0].string());
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] ^= 0x5a;
  write_bytes(entries[0], bytes);
  bytes = slurp(entries[1].string());
  write_bytes(entries[1], bytes.substr(0, bytes.size() / 2));
  const std::string h5py = "/usr/bin/python3 -c \"import h5py; f = h5py.File('" +
                           entries[2].string() +
                           "', 'w'); f.attrs['title'] = 'not ours'; f['x'] = [1.0, 2.0]\"";
  REQUIRE(std::system(h5py.c_str()) == 0);
  fs::copy_file(first, entries[3], fs::copy_options::overwrite_existing);
  fs::copy_file(entries[10], entries[4], fs::copy_options::overwrite_existing);
  write_bytes(entries[5], "");
  const std::vector<fs::path> damaged(entries.begin(), entries.begin() + 6);

  r = run_cli("run " + study + " --cache '" + cache.string() + "' -o " + second, 600);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("24 cases: 6 computed, 18 cached, 0 failed") != std::string::npos);
  for (const auto& p : damaged) {
    INFO(p);
    CHECK(r.err.find("warning: cache entry of case") != std::string::npos);
    CHECK(r.err.find(p.string()) != std::string::npos);  // the entry is named
  }
  check_identical(first, second);

  // The damaged entries were replaced: everything reads, nothing is left to run.
  CHECK(check_cache_readable(cache) == 24);
  r = run_cli("run " + study + " --dry-run --cache '" + cache.string() + "'");
  CHECK(r.out.find("24 cases: 0 to run, 24 cached") != std::string::npos);
  r = run_cli("run " + study + " --cache '" + cache.string() + "' -o " + second, 600);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("warning") == std::string::npos);
  CHECK(r.err.find("24 cases: 0 computed, 24 cached, 0 failed") != std::string::npos);
  check_identical(first, second);
  fs::remove_all(dir);
}

TEST_CASE("two runs of one study sharing a cache both succeed and leave it consistent",
          "[study][runner][cache]") {
  const auto dir = temp_dir("cache_concurrent");
  const fs::path cache = dir / "cache";
  const std::string study = "tests/data/studies/sweep24.yaml";
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  const std::string same = (dir / "same.h5").string();
  // Two writers of the same entries and of the same output file, then of different outputs.
  for (const auto& outputs : {std::pair{same, same}, std::pair{a, b}}) {
    const pid_t one = start_run({study, "-q", "-j", "1", "--cache", cache.string(), "-o", outputs.first});
    const pid_t two = start_run({study, "-q", "-j", "1", "--cache", cache.string(), "-o", outputs.second});
    CHECK(wait_exit_code(one) == 0);
    CHECK(wait_exit_code(two) == 0);
    CHECK(check_cache_readable(cache) == 24);
  }
  CHECK(ccflutter::io::read_result_file(same).cases.size() == 24);
  check_identical(a, b);
  check_identical(a, same);
  const auto r = run_cli("run " + study + " --dry-run --cache '" + cache.string() + "'");
  CHECK(r.out.find("24 cases: 0 to run, 24 cached") != std::string::npos);
  std::ifstream manifest(cache / "manifests" / "sweep24.tsv");
  int ids = 0;
  for (std::string line; std::getline(manifest, line);) ++ids;
  CHECK(ids == 24);  // both runs' manifest updates kept (they are locked)
  fs::remove_all(dir);
}

TEST_CASE("SIGKILL at random moments leaves no partial file under a final name, the rerun is "
          "identical to an uninterrupted run",
          "[study][runner][cache]") {
  const auto dir = temp_dir("cache_kill");
  const fs::path cache = dir / "cache";
  const std::string study = "tests/data/runner/kill.yaml";
  const std::string reference = (dir / "reference.h5").string();
  const std::string out = (dir / "out.h5").string();
  REQUIRE(run_cli("run " + study + " -q --no-cache -j 2 -o " + reference, 600).exit_code == 0);

  std::mt19937 rng(std::random_device{}());
  std::uniform_int_distribution<int> delay_ms(200, 3000);
  for (int k = 0; k < 4; ++k) {
    const int delay = delay_ms(rng);
    INFO("kill " << k << " after " << delay << " ms");
    const pid_t child = start_run({study, "-q", "-j", "2", "--cache", cache.string(), "-o", out});
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    kill(child, SIGKILL);
    wait_exit_code(child);
    check_cache_readable(cache);
    if (fs::exists(out)) CHECK_NOTHROW(ccflutter::io::read_result_file(out));
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      INFO(name);
      CHECK((name == "cache" || name == "reference.h5" || name == "out.h5" ||
             std::regex_match(name, std::regex(R"(out\.h5\.tmp\.[0-9]+)"))));
    }
  }

  // Temporaries: of a dead process and old (removed by the next run), of a dead process but
  // recent (kept: it may be another host's write in progress), of a live process (kept).
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  fs::create_directories(cache / "manifests");
  const std::string dead = "4194999";  // above any pid_max
  const fs::path stale[] = {cache / ("0123abcd.h5.tmp." + dead),
                            cache / "manifests" / ("kill.tsv.tmp." + dead),
                            dir / ("out.h5.tmp." + dead)};
  const fs::path kept[] = {cache / ("4567abcd.h5.tmp." + std::to_string(getpid())),
                           cache / ("89abcdef.h5.tmp." + dead + "1")};
  for (const auto& p : stale) {
    write_bytes(p, "partial");
    fs::last_write_time(p, old);
  }
  write_bytes(kept[0], "partial");
  fs::last_write_time(kept[0], old);
  write_bytes(kept[1], "partial");

  const auto r = run_cli("run " + study + " --cache '" + cache.string() + "' -o " + out, 600);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("warning") == std::string::npos);
  check_identical(reference, out);
  CHECK(check_cache_readable(cache) == 12);
  for (const auto& p : stale) CHECK_FALSE(fs::exists(p));
  for (const auto& p : kept) CHECK(fs::exists(p));
  const auto dry = run_cli("run " + study + " --dry-run --cache '" + cache.string() + "'");
  INFO(dry.out << dry.err);
  CHECK(dry.out.find("12 cases: 0 to run, 12 cached") != std::string::npos);
  fs::remove_all(dir);
}
