// Robustness, kind 1: outputs that would destroy inputs or system files (the robustness issue).
// Every output path (-o, --depfile, the cache and its manifests, merge's output) is checked
// before any case is computed: not an input of the run by identity (also through links or other
// spellings), a regular file or nothing, where the user asked (a study name is a name, not a
// path). The inputs stay byte for byte; nothing is computed; no temporary is left behind.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <filesystem>
#include <string>
#include <vector>

#include "robust_support.hpp"

using namespace ccflutter::testing;
namespace fs = std::filesystem;

namespace {


/// A copy of the cheap study, its base and the CC17 table in `dir` (so that tests may point
/// outputs at them): returns the study path.
fs::path copy_inputs(const fs::path& dir) {
  fs::create_directories(dir / "airfoils");
  fs::copy_file(kRepo + "/configs/baseline.yaml", dir / "baseline.yaml");
  fs::copy_file(kRepo + "/configs/airfoils/cc17_representative.yaml",
                dir / "airfoils/cc17_representative.yaml");
  std::string study = slurp(kRepo + "/tests/data/robust/cheap.yaml");
  const std::string from = "../../../configs/baseline.yaml";
  study.replace(study.find(from), from.size(), "baseline.yaml");
  write_bytes(dir / "cheap.yaml", study);
  return dir / "cheap.yaml";
}

/// Refused before computing: `code`, `message` in stderr, no progress (nothing computed).
void check_refused(const RunResult& r, int code, const std::string& message) {
  INFO("stderr:\n" << r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == code);
  CHECK(r.err.find(message) != std::string::npos);
  CHECK(r.err.find("cases:") == std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
}

}  // namespace

TEST_CASE("an output (-o, --depfile, merge) onto an input of the run is refused, the inputs intact",
          "[robust][outputs]") {
  const auto dir = temp_dir("robust_inputs");
  const fs::path study = copy_inputs(dir);
  const fs::path base = dir / "baseline.yaml", table = dir / "airfoils/cc17_representative.yaml";
  const std::vector<fs::path> inputs = {study, base, table};
  std::vector<std::string> before;
  for (const auto& p : inputs) before.push_back(slurp(p.string()));
  fs::create_hard_link(base, dir / "hard_link.yaml");
  fs::create_symlink(table, dir / "sym_link.yaml");
  const std::string cache = (dir / "cache").string();

  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string s = study.string();
  const std::vector<Case> cases = {
      // the examples of the issue
      {{"run", s, "-q", "-o", s}, "-o: '" + s + "' is an input of this run"},
      {{"run", s, "-q", "-o", base.string()}, "is an input of this run"},
      {{"run", s, "-q", "-o", table.string()}, "is an input of this run"},
      {{"run", s, "-q", "--cache", cache, "--depfile", s}, "--depfile: '" + s + "' is an input of this run"},
      // the same files under other names: a hard link, a symbolic link, a roundabout path
      {{"run", s, "-q", "-o", (dir / "hard_link.yaml").string()}, "is an input of this run"},
      {{"run", s, "-q", "-o", (dir / "sym_link.yaml").string()}, "is an input of this run"},
      {{"run", s, "-q", "-o", (dir / "airfoils/../cheap.yaml").string()}, "is an input of this run"},
      {{"run", s, "-q", "--depfile", (dir / "hard_link.yaml").string()}, "is an input of this run"},
      // the depfile is also the result file
      {{"run", s, "-q", "-o", (dir / "out.h5").string(), "--depfile", (dir / "out.h5").string()},
       "--depfile: '" + (dir / "out.h5").string() + "' is also the result file"},
      // dry runs check the same, without writing
      {{"run", s, "--dry-run", "-o", base.string()}, "is an input of this run"},
  };
  for (const auto& c : cases) {
    const auto r = launch(c.args, 60);
    INFO(c.args[c.args.size() - 1]);
    check_refused(r, 2, c.message);
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) CHECK(slurp(inputs[i].string()) == before[i]);
  CHECK_FALSE(fs::exists(dir / "out.h5"));
  CHECK(temporaries_under(dir).empty());

  // merge: onto a shard by another name (hard link) is refused as before
  const std::string shard = (dir / "shard.h5").string();
  REQUIRE(launch({"run", s, "-q", "--no-cache", "-o", shard}, 120).exit_code == 0);
  fs::create_hard_link(shard, dir / "shard_link.h5");
  const std::string shard_bytes = slurp(shard);
  const auto r = launch({"merge", (dir / "shard_link.h5").string(), shard});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("refusing to overwrite the input") != std::string::npos);
  CHECK(slurp(shard) == shard_bytes);
  fs::remove_all(dir);
}

TEST_CASE("an output that is a device, FIFO or directory is refused (exit 3), never replaced",
          "[robust][outputs]") {
  const auto dir = temp_dir("robust_devices");
  const std::string study = kRepo + "/tests/data/robust/cheap.yaml";
  // A character device of our own (the null device's numbers) where root can make one, and the
  // system's /dev/null: a rename over it would replace it with a regular file.
  const fs::path device = dir / "null_device";
  const bool own_device = ::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
  const fs::path fifo = dir / "out.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  fs::create_directories(dir / "folder.h5");
  std::vector<std::string> targets = {"/dev/null", fifo.string(), (dir / "folder.h5").string()};
  if (own_device) targets.push_back(device.string());
  for (const auto& t : targets) {
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"run", study, "-q", "--no-cache", "-o", t},
             {"run", study, "-q", "--no-cache", "-o", (dir / "out.h5").string(), "--depfile", t}}) {
      INFO(args[args.size() - 1]);
      const auto r = launch(args, 20);  // a FIFO must not block the run
      check_refused(r, 3, "'" + t + "': it is a");
    }
  }
  // merge onto a device or FIFO
  const std::string shard = (dir / "shard.h5").string();
  REQUIRE(launch({"run", study, "-q", "--no-cache", "-o", shard}, 120).exit_code == 0);
  for (const auto& t : targets) {
    const auto r = launch({"merge", t, shard}, 20);
    INFO(t << "\n" << r.err);
    CHECK(r.exit_code == 3);
    CHECK(r.err.find("it is a") != std::string::npos);
  }
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  REQUIRE(::stat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  if (own_device) {
    REQUIRE(::stat(device.c_str(), &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
  }
  CHECK_FALSE(fs::exists(dir / "out.h5"));
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("a study name is a name: a path in it is refused before anything is written",
          "[robust][outputs]") {
  const auto dir = temp_dir("robust_names");
  const std::string base = kRepo + "/configs/baseline.yaml";
  const std::vector<std::pair<std::string, std::string>> names = {
      {"../../../x", "'../../../x' must be a name, not a path"},
      {"/tmp/ccflutter_robust_escape", "must be a name, not a path"},
      {"sub/dir", "must be a name, not a path"},
      {"..", "must be a name, not a path"},
      {"'.hidden'", "must be a name, not a path"},
      {"'back\\\\slash'", "must be a name, not a path"},
      {std::string(250, 'n'), "at most 200 bytes"},
  };
  for (const auto& [name, message] : names) {
    const fs::path study = dir / "named.yaml";
    write_bytes(study, "study: " + name + "\nbase: " + base + "\n");
    Launch l;
    l.cwd = dir.string();
    l.args = {"run", study.string(), "-q", "--cache", (dir / "cache").string()};
    const auto r = launch(l, 30);
    INFO(name << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(study.string() + ":1:8: study: ") != std::string::npos);
    CHECK(r.err.find(message) != std::string::npos);
  }
  CHECK_FALSE(fs::exists("/tmp/ccflutter_robust_escape.h5"));
  CHECK_FALSE(fs::exists(dir / "results"));
  CHECK_FALSE(fs::exists(dir / "cache"));
  CHECK_FALSE(fs::exists(dir.parent_path() / "x.h5"));
  fs::remove_all(dir);
}

TEST_CASE("an unusable cache or manifest path is named before computing", "[robust][outputs]") {
  const auto dir = temp_dir("robust_cache_paths");
  const std::string study = kRepo + "/tests/data/robust/cheap.yaml";
  const std::string out = (dir / "out.h5").string();
  // the cache folder is a regular file (an input, even)
  auto r = launch({"run", study, "-q", "--cache", kRepo + "/configs/baseline.yaml", "-o", out}, 30);
  check_refused(r, 3, "cannot create the cache folder '" + kRepo + "/configs/baseline.yaml': it is a");
  // the manifest is a directory (it used to be an internal error leaving a temporary), a FIFO
  // (it would block), or its lock is a FIFO
  for (const std::string name : {"cheap.tsv", "cheap.tsv.lock"}) {
    for (const bool as_fifo : {false, true}) {
      const fs::path cache = dir / ("cache_" + name + (as_fifo ? "_fifo" : "_dir"));
      fs::create_directories(cache / "manifests");
      const fs::path manifest = cache / "manifests" / name;
      if (as_fifo) REQUIRE(::mkfifo(manifest.c_str(), 0644) == 0);
      else fs::create_directories(manifest);
      r = launch({"run", study, "-q", "--cache", cache.string(), "-o", out}, 20);
      INFO(manifest);
      check_refused(r, 3, "cannot write the cache manifest '" + manifest.string() + "': it is a");
      r = launch({"run", study, "--dry-run", "--cache", cache.string()}, 20);
      check_refused(r, 3, "cannot write the cache manifest");
    }
  }
  CHECK_FALSE(fs::exists(out));
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}
