#include "ccflutter/study/result_store.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>

#include <sys/stat.h>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/core/version.hpp"
#include "ccflutter/io/checksum.hpp"
#include "ccflutter/io/files.hpp"
#include "ccflutter/study/conditions.hpp"

namespace ccflutter::study {

namespace fs = std::filesystem;

namespace {

/// This process's executable: software version, commit, and the identity of its file (device,
/// inode, size, modification time in ns), once per process. The I/O and outcome-table code that
/// made a stored file is not in the case keys, so only the same build may reuse it: any rebuild
/// (a new file) is a miss. "" if it cannot be examined.
const std::string& executable_identity() {
  static const std::string identity = []() -> std::string {
    struct stat st {};
    if (::stat("/proc/self/exe", &st) != 0) return "";
    return fmt::format("{} {} {}:{}:{}:{}.{:09}", software_version(), git_commit(),
                       static_cast<unsigned long long>(st.st_dev),
                       static_cast<unsigned long long>(st.st_ino),
                       static_cast<long long>(st.st_size), static_cast<long long>(st.st_mtim.tv_sec),
                       static_cast<long>(st.st_mtim.tv_nsec));
  }();
  return identity;
}

std::string bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return fmt::format("{:016x}", u);
}

std::string shard_prefix(const RunOptions& o) {
  return fmt::format("shard-{}-of-{}.", o.shard_index, o.shard_count);
}

}  // namespace

std::string result_store_key(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                             const RunOptions& options) {
  const std::string& exe = executable_identity();
  if (exe.empty()) return "";
  io::Sha256 h;
  const auto add = [&](const std::string& field) {  // length-prefixed: fields cannot run together
    const std::string head = fmt::format("{}:", field.size());
    h.update(head.data(), head.size());
    h.update(field.data(), field.size());
  };
  add("ccflutter study result v1");
  add(exe);
  add(study.study.name);
  add(study.study.source_text);
  add(std::to_string(study.study.cases.size()));
  add(options.study_key);
  add(shard_prefix(options));
  for (const auto& k : study.study.swept_keys) add(k);
  for (const auto& p : plan) {
    const auto& c = study.study.cases.at(static_cast<std::size_t>(p.index));
    // What the runner stores of the case besides its result (make_result_case, case_conditions).
    const io::ResultCase rc = make_result_case(c, p.key, {});
    add(std::to_string(p.index));
    add(p.id);
    add(p.key);
    add(rc.resolved_yaml);
    for (const auto& [name, text] : rc.parameters) add(name + "=" + text);
    const auto k = case_conditions(study.configs.at(static_cast<std::size_t>(p.index)).definition);
    add(bits(k.density) + bits(k.speed_of_sound) + bits(k.structural_damping));
  }
  return h.hex();
}

std::string result_store_folder(const std::string& cache_dir, const std::string& study_name) {
  return (fs::path(cache_dir) / "studies" / study_name).string();
}

std::string result_store_path(const LoadedStudy& study, const RunOptions& options,
                              const std::string& key) {
  return (fs::path(result_store_folder(options.cache_dir, study.study.name)) /
          (shard_prefix(options) + key + ".h5"))
      .string();
}

void store_result_image(const LoadedStudy& study, const RunOptions& options,
                        const std::string& key, const std::string& image) {
  const fs::path folder = result_store_folder(options.cache_dir, study.study.name);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw IoError(fmt::format("cannot create the folder '{}': {}", folder.string(), ec.message()));
  const std::string path = result_store_path(study, options, key);
  io::check_output_path(path, "stored study result", "--cache", input_files(study), false);
  io::write_file_atomically(path, image, io::Durability::Sealed);
  // The older results of this study and shard are of other plans or builds: removed (another
  // run that stores one at the same moment costs at most a miss later).
  const std::string prefix = shard_prefix(options);
  const std::string mine = fs::path(path).filename().string();
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name != mine && name.rfind(prefix, 0) == 0 && it->path().extension() == ".h5") {
      std::error_code e;
      if (it->is_regular_file(e)) fs::remove(it->path(), e);
    }
  }
}

}  // namespace ccflutter::study
