// Robustness, kind 5: cost out of proportion (the robustness issue). No file is read whole
// before its size and seal are checked: a damaged 3 GB cache entry, result file, manifest or
// table cache file is refused (or, when its seal holds a matching size, hashed in blocks) by a
// process whose address space is limited to 1 GB. The cached rerun's speed is in `make bench`
// (BM_CachedRerun), not here: no timed tests.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "ccflutter/io/checksum.hpp"
#include "robust_support.hpp"

using namespace ccflutter::testing;
namespace fs = std::filesystem;

namespace {

constexpr long long kOneGiB = 1LL << 30;

/// A sparse file of `size` bytes starting with `head` (no disk space used).
void sparse_file(const fs::path& path, const std::string& head, long long size) {
  write_bytes(path, head);
  REQUIRE(::truncate(path.c_str(), size) == 0);
}

/// The 512-byte seal block of a sealed file of `size` bytes, content digest `digest`.
std::string seal_block(const std::string& digest, long long size) {
  std::string block = "ccflutter-sha256:" + digest + "\nsize:" + std::to_string(size) + "\n";
  block.resize(512, '\0');
  return block;
}

RunResult limited(const std::vector<std::string>& args, double timeout = 120) {
  Launch l;
  l.args = args;
  l.memory_limit = kOneGiB;
  return launch(l, timeout);
}

}  // namespace

TEST_CASE("a damaged 3 GB cache entry is refused without being read whole", "[robust][cost]") {
  const auto dir = temp_dir("robust_huge_entry");
  const fs::path cache = dir / "cache";
  const std::string out = (dir / "out.h5").string();
  REQUIRE(launch({"run", kCheap, "-q", "--cache", cache.string(), "-o", out}, 120).exit_code == 0);
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache))
    if (e.path().extension() == ".h5") entries.push_back(e.path());
  REQUIRE(entries.size() == 2);
  const std::string real = slurp(entries[0].string());
  // 0: 3 GB with the entry's own seal (wrong size: refused before reading); 1: 3 GB with no seal
  sparse_file(entries[0], real, 3 * kOneGiB);
  sparse_file(entries[1], "garbage", 3 * kOneGiB);
  fs::remove_all(cache / "studies");  // no stored study result: the entries are read
  auto r = limited({"run", kCheap, "--cache", cache.string(), "-o", out});
  INFO(r.err);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find(entries[0].string() + ": corrupted or truncated file: 3221225472 bytes, its seal says") !=
        std::string::npos);
  CHECK(r.err.find(entries[1].string() + ": not a sealed ccflutter file") != std::string::npos);
  CHECK(r.err.find("2 cases: 2 computed, 0 cached, 0 failed") != std::string::npos);
  for (const auto& e : entries) CHECK(fs::file_size(e) < 1000000);  // rewritten

  // A seal whose size matches a 1.5 GB file (more than the process may allocate): the content is
  // hashed in blocks and found damaged; the entry is recomputed.
  const long long big = 3 * kOneGiB / 2;
  sparse_file(entries[0], seal_block(std::string(64, '0'), big), big);
  fs::remove_all(cache / "studies");
  r = limited({"run", kCheap, "--cache", cache.string(), "-o", out}, 300);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find(entries[0].string() + ": corrupted or truncated file: checksum sha256:000") !=
        std::string::npos);
  CHECK(r.err.find("2 cases: 1 computed, 1 cached, 0 failed") != std::string::npos);
  CHECK(temporaries_under(dir).empty());

  // The stored study result (study/result_store.hpp) as a 3 GB file with its own seal: refused
  // by its size before it is read, the entries are read instead.
  std::vector<fs::path> stored;
  for (const auto& e : fs::recursive_directory_iterator(cache / "studies"))
    if (e.path().extension() == ".h5") stored.push_back(e.path());
  REQUIRE(stored.size() == 1);
  sparse_file(stored[0], slurp(stored[0].string()), 3 * kOneGiB);
  r = limited({"run", kCheap, "--cache", cache.string(), "-o", out});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find(stored[0].string() + ": corrupted or truncated file: 3221225472 bytes, its seal says") !=
        std::string::npos);
  CHECK(r.err.find("2 cases: 0 computed, 2 cached, 0 failed") != std::string::npos);
  CHECK(fs::file_size(stored[0]) < 1000000);  // stored again
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}

TEST_CASE("3 GB result files, manifests, tables and studies are refused quickly in bounded memory",
          "[robust][cost]") {
  const auto dir = temp_dir("robust_huge_files");
  const std::string good = (dir / "good.h5").string();
  REQUIRE(launch({"run", kCheap, "-q", "--no-cache", "-o", good}, 120).exit_code == 0);
  const std::string bytes = slurp(good);
  const fs::path huge = dir / "huge.h5";
  sparse_file(huge, bytes, 3 * kOneGiB);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"summary", "--json", huge.string()},
           {"compare", good, huge.string()},
           {"merge", (dir / "merged.h5").string(), huge.string()}}) {
    const auto r = limited(args, 60);
    INFO(args[0] << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(huge.string() + ": corrupted or truncated file: 3221225472 bytes") != std::string::npos);
  }
  CHECK_FALSE(fs::exists(dir / "merged.h5"));

  // A 3 GB manifest (it is read when planning): named, refused, not read.
  const fs::path cache = dir / "cache";
  fs::create_directories(cache / "manifests");
  sparse_file(cache / "manifests/cheap.tsv", "sweep=0\tabc\n", 3 * kOneGiB);
  auto r = limited({"run", kCheap, "--dry-run", "--cache", cache.string()});
  INFO(r.err);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find((cache / "manifests/cheap.tsv").string() + "' is 3221225472 bytes, more than") !=
        std::string::npos);

  // A 3 GB file where the parsed CC17 table is cached: ignored, the YAML is used.
  const fs::path tables = dir / "tables";
  fs::create_directories(tables);
  const std::string table = slurp(kRepo + "/configs/airfoils/cc17_representative.yaml");
  sparse_file(tables / (ccflutter::io::sha256_hex(table) + ".p1.table"), "x", 3 * kOneGiB);
  Launch l;
  l.args = {"validate", kCheap};
  l.memory_limit = kOneGiB;
  l.env = {{"CCFLUTTER_TABLE_CACHE", tables.string()}};
  r = launch(l, 60);
  CHECK(r.exit_code == 0);
  CHECK(fs::file_size(tables / (ccflutter::io::sha256_hex(table) + ".p1.table")) < 1000000);

  // A 3 GB study or base file: "too large" after reading at most the 8 MiB a config may have.
  sparse_file(dir / "huge.yaml", "units: US\n", 3 * kOneGiB);
  r = limited({"validate", (dir / "huge.yaml").string()});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("is too large to be a config, study or airfoil table") != std::string::npos);
  CHECK(temporaries_under(dir).empty());
  fs::remove_all(dir);
}
