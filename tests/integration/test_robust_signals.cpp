// Robustness, kind 3: hangs and ignored signals (the robustness issue). SIGINT, SIGTERM and
// SIGHUP are honoured in every phase (planning, reading the cache, computing, writing, waiting
// for a lock) within a second plus the time of one case: exit 130, completed cases kept, no
// temporary left. A case that never ends is abandoned a second after the signal. Nothing blocks
// on a FIFO.
//
// Latencies are checked against kPatience, a bound loose enough for a loaded CI machine: the
// point is "answers", not "how fast" (benchmarks measure speed).
#include <catch2/catch.hpp>

#include <sys/file.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "ccflutter/io/checksum.hpp"
#include "ccflutter/io/result_file.hpp"
#include "robust_support.hpp"

using namespace ccflutter::testing;
namespace fs = std::filesystem;

namespace {

// Seconds from the signal to the exit, at most: a case, a second of grace and the writing of
// the completed cases, on a loaded machine (ctest -j, sanitizers). A 2000-case result file
// takes about 2 CPU-seconds to write, hence the larger bound for the big studies.
constexpr double kPatience = 10.0;
constexpr double kPatienceLarge = 30.0;

/// Signal `child` once `ready()` holds (or after `fallback` seconds); the exit within
/// kPatience. Returns the result and whether the child was still running when signalled.
std::pair<RunResult, bool> interrupt(Child& child, int sig, const std::function<bool()>& ready,
                                     double fallback = 30, double patience = kPatience) {
  // Ready, and past the start-up of the process (a loaded machine can take longer than the
  // `ready` delay to reach main(), and a signal before it kills the process by default).
  eventually([&] { return (ready() && child.catches(sig)) || !child.running(); }, fallback);
  const bool was_running = child.running();
  const auto at = std::chrono::steady_clock::now();
  child.signal(sig);
  RunResult r = child.wait(60);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - at).count();
  INFO("signal " << sig << " answered in " << took << " s\nstderr:\n" << r.err);
  if (was_running) CHECK(took < patience);
  return {r, was_running};
}

int count_entries(const fs::path& cache) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(cache, ec), end; !ec && it != end; it.increment(ec))
    n += it->path().extension() == ".h5";
  return n;
}

/// The key of case `index` in `study`, from a dry run.
std::string key_of(const std::string& study, int index) {
  const auto r = launch({"run", study, "--dry-run", "--no-cache"});
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    int i = -1;
    std::string id, key;
    if (words >> i >> id >> key && i == index) return key;
  }
  return "";
}

}  // namespace

TEST_CASE("a case that computes for long: SIGINT and SIGTERM abandon it a second later, exit "
          "130, the file written",
          "[robust][signals][runner]") {
  // The run must answer a signal while a case computes, however long the case: the case is
  // abandoned a second after the signal (it is not in the file), the file says complete = false.
  const auto dir = temp_dir("robust_long_case");
  const std::string study = kRepo + "/tests/data/robust/long_case.yaml";
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string out = (dir / ("out" + std::to_string(sig) + ".h5")).string();
    Launch l;
    l.args = {"run", study, "-j", "1", "--cache", (dir / "cache").string(), "-o", out};
    Child child(l);
    auto [r, was_running] = interrupt(child, sig, [&] {
      // the case has been computing for a second
      return child.err_so_far().find("1 cases: 1 to run") != std::string::npos && child.seconds() > 1.5;
    });
    REQUIRE(was_running);  // tens of CPU-seconds: still computing
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 130);
    CHECK(r.err.find("abandoned") != std::string::npos);
    CHECK(r.err.find(std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM")) !=
          std::string::npos);
    const auto file = ccflutter::io::read_result_file(out);
    CHECK_FALSE(file.complete);
    CHECK(file.cases.empty());
  }
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("a case whose numbers overflow fails at once with a message, the others complete",
          "[robust][signals][runner]") {
  // The examples: flight.density 1e300 (or airfoil slopes of 1e300) made the optimal assignment
  // loop for ever, deaf to SIGINT and SIGTERM. Now each such case fails by itself (exit 1).
  const auto dir = temp_dir("robust_overflow");
  const struct {
    std::vector<std::string> args;
    std::string reason;
  } cases[] = {
      {{"--set", "flight.density=1e+300"}, "overflowed"},
      {{"--set", "wing.airfoil={lift_slope: 1e300, aero_center: 0.25}"}, "overflowed"},
      {{"--set", "wing.airfoil={lift_slope: 6.28, moment_slope: 1e300}"}, "overflowed"},
      {{"--set", "tail.lift_slope=1e300"}, "overflowed"},
      {{"--set", "wing.chord=1e150"}, "non-finite entries (overflow"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"run", kCheap, "--no-cache", "-o", (dir / "out.h5").string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = launch(args, 60);
    INFO(c.args.back() << "\n" << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("case 0 sweep=0: failed in") != std::string::npos);
    CHECK(r.err.find(c.reason) != std::string::npos);
    CHECK(r.err.find("2 cases: 2 computed, 0 cached, 2 failed") != std::string::npos);
  }
  // a study file of its own (tests/data/robust/hang_density.yaml) beside a sane study
  const auto r = launch({"run", kRepo + "/tests/data/robust/hang_density.yaml", "--no-cache", "-o",
                         (dir / "density.h5").string()}, 60);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("the roots overflowed") != std::string::npos);
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("a search study answers SIGINT and SIGTERM between and inside its rounds",
          "[robust][signals]") {
  // search: studies (study/adaptive.hpp) run round after round; a signal ends the run after the
  // cases in progress, the file holds the evaluations done with complete = false.
  const auto dir = temp_dir("robust_search_signals");
  const std::string study = kRepo + "/tests/data/robust/search_cheap.yaml";
  // a denser airspeed grid: 1.7 s in all on the idle development machine (0.6 s with 1000
  // airspeeds, 1.0 s with 5000 once the per-case cost came down), rounds of a fraction of a second.
  // Each run has a cache of its own: a rerun from a shared cache is over in 0.4 s, before the
  // later signal.
  const std::string dense = "flight.velocity={start: 80, stop: 1000, num: 10000}";
  int index = 0;
  std::map<int, int> cut_short;
  for (const int sig : {SIGINT, SIGTERM}) {
    for (const double delay : {0.4, 1.0}) {
      const std::string out = (dir / ("s" + std::to_string(index) + ".h5")).string();
      const std::string cache = (dir / ("cache" + std::to_string(index++))).string();
      Launch l;
      l.args = {"run", study, "-j", "2", "--cache", cache, "--set", dense, "-o", out};
      Child child(l);
      auto [r, was_running] = interrupt(child, sig, [&] { return child.seconds() > delay; });
      if (!was_running) continue;  // a fast machine finished first
      INFO(r.err);
      CHECK(r.signal == 0);
      CHECK(temporaries_under(dir).empty());
      if (r.exit_code == 0) {
        // The signal landed after the run had finished (file written, last line printed, the
        // process on its way out): a whole file, no interruption reported. The early signals
        // below must still cut runs short.
        CHECK(r.err.find("interrupted by") == std::string::npos);
        CHECK(ccflutter::io::read_result_file(out).complete);
        continue;
      }
      CHECK(r.exit_code == 130);
      CHECK(r.err.find("interrupted by") != std::string::npos);
      if (fs::exists(out)) {
        // A signal during the rounds leaves complete = false and says so; one that arrives while
        // the last file is written leaves a whole file that says it is complete.
        const bool complete = ccflutter::io::read_result_file(out).complete;
        CHECK(complete == (r.err.find("INTERRUPTED (complete=false)") == std::string::npos));
        if (!complete) ++cut_short[sig];
      }
    }
  }
  // the early signals (0.4 s into a 1.7 s search) arrive during the rounds, for either signal
  CHECK(cut_short[SIGINT] > 0);
  CHECK(cut_short[SIGTERM] > 0);
  fs::remove_all(dir);
}

TEST_CASE("SIGTERM, SIGINT and SIGHUP while planning, reading the cache, computing and merging "
          "exit 130 at once",
          "[robust][signals]") {
  const auto dir = temp_dir("robust_phases");
  const std::string cache = (dir / "cache").string();
  // A cache of 2000 small cases.
  auto r = launch({"run", kMany, "-q", "-j", "2", "--cache", cache, "-o", (dir / "all.h5").string()}, 600);
  REQUIRE(r.exit_code == 0);
  REQUIRE(count_entries(cache) == 2000);
  // Without the stored study result (study/result_store.hpp) a rerun reads the 2000 entries.
  fs::remove_all(fs::path(cache) / "studies");

  // The examples: a fully cached rerun ignored SIGTERM (and exited 0 after 36 s); SIGINT at 74 %
  // of a study exited 0. Signals at several moments of a cached rerun (planning, reading,
  // writing): always exit 130, never a partial file under the final name.
  std::mt19937 rng(5);
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const std::string out = (dir / "rerun.h5").string();
    fs::remove_all(fs::path(cache) / "studies");  // stored by a rerun that finished first
    Launch l;
    l.args = {"run", kMany, "-q", "--cache", cache, "-o", out};
    Child child(l);
    const double delay = 0.2 + 0.4 * (rng() % 5);
    auto [res, was_running] =
        interrupt(child, sig, [&] { return child.seconds() > delay; }, 30, kPatienceLarge);
    if (!was_running) continue;  // a fast machine finished first
    CHECK(res.signal == 0);
    CHECK(res.exit_code == 130);
    if (fs::exists(out)) CHECK_NOTHROW(ccflutter::io::read_result_file(out));
    CHECK(temporaries_under(dir).empty());
  }

  // Computing: SIGINT part-way through keeps the completed cases in the file and the cache.
  const std::string fresh = (dir / "fresh").string();
  const std::string out = (dir / "partial.h5").string();
  Launch l;
  l.args = {"run", kMany, "-q", "-j", "2", "--cache", fresh, "-o", out};
  Child child(l);
  auto [res, was_running] =
      interrupt(child, SIGINT, [&] { return count_entries(fresh) >= 50; }, 120, kPatienceLarge);
  REQUIRE(was_running);
  CHECK(res.exit_code == 130);
  const auto partial = ccflutter::io::read_result_file(out);
  CHECK_FALSE(partial.complete);
  CHECK(partial.cases.size() >= 50);
  CHECK(partial.cases.size() < 2000);
  CHECK(count_entries(fresh) >= static_cast<int>(partial.cases.size()));
  CHECK(temporaries_under(dir).empty());

  // Planning (the example: SIGTERM during planning exited 143 without a message).
  const std::string big = kRepo + "/tests/data/robust/plan_100k.yaml";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", big, "-q", "--cache", cache, "-o", (dir / "big.h5").string()},
           {"run", big, "--dry-run", "--no-cache"},
           {"validate", big}}) {
    Launch p;
    p.args = args;
    Child c(p);
    auto [pr, running] = interrupt(c, SIGTERM, [&] { return c.seconds() > 0.5; });
    REQUIRE(running);
    CHECK(pr.exit_code == 130);
    CHECK(pr.err.find("interrupted by SIGTERM") != std::string::npos);
    if (args[0] == "run") CHECK(pr.err.find("while planning: nothing was run") != std::string::npos);
  }
  CHECK_FALSE(fs::exists(dir / "big.h5"));

  // merge: a signal while it writes removes its temporary.
  for (const double delay : {0.3, 0.8, 1.5}) {
    const std::string merged = (dir / "merged.h5").string();
    Launch m;
    m.args = {"merge", merged, (dir / "all.h5").string()};
    Child c(m);
    auto [mr, running] = interrupt(c, SIGINT, [&] { return c.seconds() > delay; });
    if (running) CHECK(mr.exit_code == 130);
    CHECK(temporaries_under(dir).empty());
    std::error_code ec;
    fs::remove(merged, ec);
  }
  // Two signals: the second ends the run at once (here, maybe while the file is written).
  {
    fs::remove_all(fs::path(cache) / "studies");
    Launch t;
    t.args = {"run", kMany, "-q", "--cache", cache, "-o", (dir / "twice.h5").string()};
    Child c(t);
    eventually([&] { return c.seconds() > 1.0; }, 5);
    c.signal(SIGTERM);
    c.signal(SIGTERM);
    const auto tr = c.wait(60);
    CHECK(tr.exit_code == 130);
    CHECK(temporaries_under(dir).empty());
  }
  fs::remove_all(dir);
}

TEST_CASE("a FIFO in the cache or in the table cache never blocks a run", "[robust][signals]") {
  const auto dir = temp_dir("robust_fifo");
  const fs::path cache = dir / "cache", tables = dir / "tables";
  fs::create_directories(cache);
  fs::create_directories(tables);
  // The example: a FIFO named like a cache entry of the run.
  const std::string key = key_of(kCheap, 0);
  REQUIRE(key.size() == 64);
  REQUIRE(::mkfifo((cache / (key + ".h5")).c_str(), 0644) == 0);
  // A FIFO where the parsed CC17 table would be cached.
  const std::string table = slurp(kRepo + "/configs/airfoils/cc17_representative.yaml");
  const std::string hash = ccflutter::io::sha256_hex(table);
  REQUIRE(::mkfifo((tables / (hash + ".p1.table")).c_str(), 0644) == 0);
  Launch l;
  l.args = {"run", kCheap, "--cache", cache.string(), "-o", (dir / "out.h5").string()};
  l.env = {{"CCFLUTTER_TABLE_CACHE", tables.string()}};
  const auto r = launch(l, 60);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("is unreadable, recomputing") != std::string::npos);
  CHECK(r.err.find("it is a FIFO, not a regular file") != std::string::npos);
  CHECK(r.err.find("2 cases: 2 computed, 0 cached, 0 failed") != std::string::npos);
  struct stat st {};
  CHECK((::stat((cache / (key + ".h5")).c_str(), &st) == 0 && S_ISREG(st.st_mode)));  // replaced
  // validate and airfoil with the FIFO table cache (it is not replaced: a FIFO is not ours)
  l.args = {"validate", kCheap};
  CHECK(launch(l, 30).exit_code == 0);
  l.args = {"airfoil", kRepo + "/configs/airfoils/cc17_representative.yaml", "--mach", "0.3", "--cmu", "0"};
  CHECK(launch(l, 30).exit_code == 0);
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("a held manifest lock is waited for with a message, and a signal ends the wait",
          "[robust][signals]") {
  const auto dir = temp_dir("robust_lock");
  const fs::path cache = dir / "cache";
  fs::create_directories(cache / "manifests");
  const fs::path lock = cache / "manifests/cheap.tsv.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX) == 0);  // another run, updating the manifest

  // The example: a held lock blocked with no message. Now a message, and SIGTERM ends the wait.
  const std::string out = (dir / "out.h5").string();
  Launch l;
  l.args = {"run", kCheap, "--cache", cache.string(), "-o", out};
  Child child(l);
  auto [r, running] = interrupt(child, SIGTERM, [&] {
    return child.err_so_far().find("waiting for the lock") != std::string::npos;
  });
  REQUIRE(running);
  CHECK(r.exit_code == 130);
  CHECK(r.err.find("warning: waiting for the lock '" + lock.string() + "'") != std::string::npos);
  CHECK(ccflutter::io::read_result_file(out).complete);  // written before the manifest
  CHECK_FALSE(fs::exists(cache / "manifests/cheap.tsv"));

  // Released while it waits: the run goes on and records its ids.
  Child second(l);
  REQUIRE(eventually([&] { return second.err_so_far().find("waiting for the lock") != std::string::npos; }, 60));
  ::flock(fd, LOCK_UN);
  ::close(fd);
  const auto done = second.wait(60);
  CHECK(done.exit_code == 0);
  CHECK(fs::exists(cache / "manifests/cheap.tsv"));
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}
