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
    if (name == "studies") {  // stored study results (study/result_store.hpp): result files
      for (const auto& f : fs::recursive_directory_iterator(e.path()))
        if (f.is_regular_file() && !std::regex_match(f.path().filename().string(), kTemporary)) {
          INFO(f.path());
          CHECK_NOTHROW(ccflutter::io::read_result_file(f.path().string()));
        }
      continue;
    }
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
  fs::remove_all(cache / "studies");  // no stored study result: the entries are read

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
  fs::create_directories(cache / "studies" / "kill");
  const fs::path stale[] = {cache / ("0123abcd.h5.tmp." + dead),
                            cache / "manifests" / ("kill.tsv.tmp." + dead),
                            cache / "studies" / "kill" / ("shard-0-of-1.0123.h5.tmp." + dead),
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

namespace {

/// The stored study results of `study` in `cache` (study/result_store.hpp).
std::vector<fs::path> stored_results(const fs::path& cache, const std::string& study) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(cache / "studies" / study, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".h5") out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("a fully cached rerun writes the stored study result with its own provenance, and a "
          "damaged or foreign one is a miss with a warning",
          "[study][runner][cache]") {
  const auto dir = temp_dir("cache_stored_result");
  const fs::path cache = dir / "cache";
  const std::string study = "tests/data/studies/sweep24.yaml";
  const std::string first = (dir / "first.h5").string(), second = (dir / "second.h5").string();
  const auto rerun = [&] {
    return run_cli("run " + study + " --cache '" + cache.string() + "' -o " + second, 600);
  };
  auto r = run_cli("run " + study + " -q --cache '" + cache.string() + "' -o " + first, 600);
  REQUIRE(r.exit_code == 0);
  const auto stored = stored_results(cache, "sweep24");
  REQUIRE(stored.size() == 1);
  CHECK(stored[0].filename().string().rfind("shard-0-of-1.", 0) == 0);

  // The stored result is used, not the entries: with every entry emptied the rerun computes
  // nothing, warns of nothing, and equals the first run; its provenance is its own.
  const auto entries = entries_of(cache);
  REQUIRE(entries.size() == 24);
  std::vector<std::string> saved;
  for (const auto& e : entries) {
    saved.push_back(slurp(e.string()));
    write_bytes(e, "");
  }
  r = rerun();
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("24 cases: 0 computed, 24 cached, 0 failed") != std::string::npos);
  CHECK(r.err.find("warning") == std::string::npos);
  check_identical(first, second);
  {
    const auto a = ccflutter::io::read_result_file(first);
    const auto b = ccflutter::io::read_result_file(second);
    CHECK(b.complete);
    CHECK(b.command_line.find("second.h5") != std::string::npos);
    CHECK(a.command_line.find("second.h5") == std::string::npos);
    CHECK(b.study_key == a.study_key);
    REQUIRE(b.cases.size() == 24);
    CHECK(b.cases[5].git_commit == a.cases[5].git_commit);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) write_bytes(entries[i], saved[i]);

  // Damaged (bytes flipped, truncated, emptied): a warning naming it, the entries are read,
  // the output is the same, and a sound one is stored again (the next rerun warns of nothing).
  for (int damage = 0; damage < 3; ++damage) {
    INFO("damage " << damage);
    const auto path = stored_results(cache, "sweep24").at(0);
    std::string bytes = slurp(path.string());
    if (damage == 0)
      for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] ^= 0x5a;
    write_bytes(path, damage == 0 ? bytes : damage == 1 ? bytes.substr(0, bytes.size() / 3) : "");
    r = rerun();
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("warning: the stored result of study 'sweep24' is unusable") != std::string::npos);
    CHECK(r.err.find(path.string()) != std::string::npos);
    CHECK(r.err.find("24 cases: 0 computed, 24 cached, 0 failed") != std::string::npos);
    check_identical(first, second);
    r = rerun();
    CHECK(r.err.find("warning") == std::string::npos);
    check_identical(first, second);
  }

  // A shard stores its own; copied under the name of the whole study's it is a miss.
  r = run_cli("run " + study + " -q --shard 0/2 --cache '" + cache.string() + "' -o " +
              (dir / "shard.h5").string(), 600);
  REQUIRE(r.exit_code == 0);
  const auto both = stored_results(cache, "sweep24");
  REQUIRE(both.size() == 2);  // shard-0-of-1 and shard-0-of-2: neither removes the other
  const fs::path whole = both[0].filename().string().rfind("shard-0-of-1.", 0) == 0 ? both[0] : both[1];
  const fs::path shard = whole == both[0] ? both[1] : both[0];
  fs::copy_file(shard, whole, fs::copy_options::overwrite_existing);
  r = rerun();
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("holds other cases than this run's") != std::string::npos);
  check_identical(first, second);

  // Another plan (an override changes every key): computed, and its result replaces the
  // stored one of this study and shard.
  r = run_cli("run " + study + " -q --set analysis.elastic_modes=3 --cache '" + cache.string() +
              "' -o " + (dir / "other.h5").string(), 600);
  REQUIRE(r.exit_code == 0);
  CHECK(stored_results(cache, "sweep24").size() == 2);
  CHECK(check_cache_readable(cache) == 48);
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    INFO(e.path());
    CHECK_FALSE(std::regex_match(e.path().filename().string(), kTemporary));
  }
  fs::remove_all(dir);
}
