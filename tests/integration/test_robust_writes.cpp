// Robustness, kind 2: write errors (the robustness issue). Every write, flush and close is
// checked, standard output included: a failed write is exit 3 with a message naming the file and
// the system's reason, never a signal, never exit 0, and no temporary is left. A cache that
// cannot be written is used for reading: the run warns and exits 0, its manifest intact.
//
// Full disks: a small tmpfs where the machine allows mounting (CI runs as root), and always also
// RLIMIT_FSIZE (`ulimit -f`: EFBIG) and /dev/full, which need no privilege.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "robust_support.hpp"

using namespace ccflutter::testing;
namespace fs = std::filesystem;

namespace {


/// Exit 3 by itself with `file` and `reason` in one line of stderr.
void check_write_error(const RunResult& r, const std::string& file, const std::string& reason) {
  INFO("stderr:\n" << r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 3);
  bool found = false;
  std::size_t at = 0;
  while ((at = r.err.find(file, at)) != std::string::npos) {
    const auto end = r.err.find('\n', at);
    found = found || r.err.substr(at, end - at).find(reason) != std::string::npos;
    ++at;
  }
  CHECK(found);
  CHECK(r.err.find("internal error") == std::string::npos);
}

/// `cheap.yaml` with a third case (sweep 20) under the name cheap3: two of its cases are cheap's.
fs::path three_case_study(const fs::path& dir) {
  std::string text = slurp(kCheap);
  text.replace(text.find("study: cheap"), 12, "study: cheap3");
  text.replace(text.find("[0, 10]"), 7, "[0, 10, 20]");
  text.replace(text.find("../../../configs"), 16, kRepo + "/configs");
  write_bytes(dir / "cheap3.yaml", text);
  return dir / "cheap3.yaml";
}

}  // namespace

TEST_CASE("standard output to a full device is exit 3 with the reason, for every command",
          "[robust][writes]") {
  const auto dir = temp_dir("robust_stdout");
  const std::string result = (dir / "r.h5").string();
  REQUIRE(launch({"run", kCheap, "-q", "--no-cache", "-o", result}, 120).exit_code == 0);
  const std::vector<std::vector<std::string>> commands = {
      {"summary", "--json", result},  // the examples of the issue
      {"run", kCheap, "--dry-run", "--no-cache"},
      {"modes", kCheap},
      {"validate", kCheap},
      {"summary", result},  // and the rest
      {"modes", "--json", kCheap},
      {"compare", result, result},
      {"table", result},
      {"table", "--csv", result},
      {"table", "--list", result},
      {"airfoil", "configs/airfoils/cc17_representative.yaml", "--mach", "0.3", "--cmu", "0.01", "--json"},
      {"aero", "--model", "wagner", "--mach", "0", "--lift-slope", "6.28", "--aero-center", "0.25",
       "--k", "0.1,0.5"},
      {"--help"},
      {"--version"},
      {"run", "--help"},
  };
  for (const auto& args : commands) {
    Launch l;
    l.args = args;
    l.stdout_path = "/dev/full";
    const auto r = launch(l, 60);
    INFO(args[0] << " " << (args.size() > 1 ? args[1] : ""));
    check_write_error(r, "standard output", "No space left on device");
  }
  fs::remove_all(dir);
}

TEST_CASE("a result file, depfile or merged file on a full disk is exit 3 naming it, no "
          "temporary left",
          "[robust][writes]") {
  const auto dir = temp_dir("robust_full");
  // ulimit -f: any file beyond 8 KiB fails with EFBIG (the result file is ~30 kB)
  for (const std::string what : {"result", "merge"}) {
    Launch l;
    const std::string out = (dir / (what + ".h5")).string();
    if (what == "result") {
      l.args = {"run", kCheap, "-q", "--no-cache", "-o", out};
    } else {
      const std::string shard = (dir / "shard.h5").string();
      REQUIRE(launch({"run", kCheap, "-q", "--no-cache", "-o", shard}, 120).exit_code == 0);
      l.args = {"merge", out, shard};
    }
    l.file_size_limit = 8192;
    const auto r = launch(l, 120);
    check_write_error(r, out, "File too large");
    CHECK_FALSE(fs::exists(out));
  }
  CHECK(temporaries_under(dir).empty());

  auto disk = SmallFileSystem::mount(dir / "disk", 64);
  if (!disk) {
    WARN("cannot mount a tmpfs here: the full-disk cases ran with RLIMIT_FSIZE only");
    fs::remove_all(dir);
    return;
  }
  const fs::path full = disk->path();
  // The example: on a full disk `run` used to segfault closing the HDF5 file (exit 139).
  disk->fill();
  const std::string out = (full / "out.h5").string();
  auto r = launch({"run", kCheap, "-q", "--no-cache", "-o", out}, 120);
  check_write_error(r, out, "No space left on device");
  CHECK_FALSE(fs::exists(out));
  // merge onto the full disk
  const std::string shard = (dir / "shard.h5").string();
  r = launch({"merge", (full / "merged.h5").string(), shard}, 60);
  check_write_error(r, (full / "merged.h5").string(), "No space left on device");
  // --depfile on the full disk: found before any case is computed
  const std::string dep = (full / "out.d").string();
  r = launch({"run", kCheap, "-q", "--no-cache", "-o", (dir / "ok.h5").string(), "--depfile", dep}, 120);
  check_write_error(r, dep, "No space left on device");
  CHECK(r.err.find("cases:") == std::string::npos);
  CHECK_FALSE(fs::exists(dir / "ok.h5"));
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir / "shard.h5");
  disk.reset();
  fs::remove_all(dir);
}

TEST_CASE("a full cache disk keeps its manifest: the run warns and exits 0", "[robust][writes]") {
  const auto dir = temp_dir("robust_full_cache");
  auto disk = SmallFileSystem::mount(dir / "cache", 64);
  if (!disk) {
    WARN("cannot mount a tmpfs here: the full cache disk is not tested");
    fs::remove_all(dir);
    return;
  }
  const fs::path cache = disk->path();
  fs::create_directories(cache / "manifests");
  const std::string manifest = "cheap_sweep=0\t" + std::string(64, 'a') + "\nother\t" +
                               std::string(64, 'b') + "\n";
  write_bytes(cache / "manifests/cheap.tsv", manifest);
  disk->fill();
  const std::string out = (dir / "out.h5").string();
  const auto r = launch({"run", kCheap, "--cache", cache.string(), "-o", out}, 120);
  INFO(r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("warning: cannot cache case") != std::string::npos);
  CHECK(r.err.find("No space left on device") != std::string::npos);
  CHECK(r.err.find("warning: the cache manifest '" + (cache / "manifests/cheap.tsv").string() +
                   "' is not updated") != std::string::npos);
  CHECK(r.err.find("2 cases: 2 computed, 0 cached, 0 failed") != std::string::npos);
  CHECK(slurp((cache / "manifests/cheap.tsv").string()) == manifest);  // not emptied
  CHECK(temporaries_under(cache).empty());
  const auto summary = launch({"summary", "--json", out});
  CHECK(summary.exit_code == 0);
  disk.reset();
  fs::remove_all(dir);
}

TEST_CASE("a read-only cache is read, a read-only output folder is refused before computing",
          "[robust][writes]") {
  const auto dir = temp_dir("robust_read_only");
  const fs::path study3 = three_case_study(dir);
  auto disk = SmallFileSystem::mount(dir / "shared", 4096);
  const bool root = ::geteuid() == 0;
  if (!disk && root) {
    WARN("root without mount: permissions do not stop root, read-only folders are not tested");
    fs::remove_all(dir);
    return;
  }
  const fs::path shared = disk ? disk->path() : dir / "shared";
  const fs::path cache = shared / "cache";
  REQUIRE(launch({"run", kCheap, "-q", "--cache", cache.string(), "-o", (dir / "first.h5").string()},
                 120).exit_code == 0);
  const auto set_writable = [&](bool writable) {  // without a mount: permissions (not root)
    const auto w = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
    const auto how = writable ? fs::perm_options::add : fs::perm_options::remove;
    fs::permissions(shared, w, how);
    for (const auto& e : fs::recursive_directory_iterator(shared))
      if (e.is_directory()) fs::permissions(e.path(), w, how);
  };
  if (disk) REQUIRE(disk->make_read_only());
  else set_writable(false);
  // The example: a complete run on a read-only shared cache used to exit 3 giving no reason.
  const std::string out = (dir / "out.h5").string();
  auto r = launch({"run", study3.string(), "--cache", cache.string(), "-o", out}, 120);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("warning: the cache folder '" + cache.string() + "' cannot be written (") !=
        std::string::npos);
  CHECK(r.err.find("3 cases: 1 computed, 2 cached, 0 failed") != std::string::npos);
  CHECK(launch({"summary", "--json", out}).exit_code == 0);
  // The example: an unwritable output folder used to be found after every case was computed.
  const std::string blocked = (shared / "results/out.h5").string();
  r = launch({"run", study3.string(), "-q", "--no-cache", "-o", blocked}, 60);
  check_write_error(r, blocked, root ? "Read-only file system" : "Permission denied");
  CHECK(r.err.find("cases:") == std::string::npos);
  r = launch({"run", study3.string(), "-q", "--no-cache", "-o", (dir / "ok.h5").string(),
              "--depfile", (shared / "out.d").string()}, 60);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("cannot write the depfile") != std::string::npos);
  CHECK(temporaries_under(dir).empty());
  if (!disk) set_writable(true);
  disk.reset();
  fs::remove_all(dir);
}
