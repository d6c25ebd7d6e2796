#pragma once
// Files written and read without surprises (the robustness issue):
//  - every write, fsync and rename is checked; a failure is an IoError that names the file and
//    gives the system's reason ("No space left on device"), and leaves no temporary behind;
//  - temporaries being written are registered, so that a signal handler can remove them;
//  - reads never block on a FIFO or device, never follow a path that is not a regular file, and
//    know a file's size before they read it (nothing is read whole before it is checked);
//  - output paths are checked before anything is computed: not an input of the run (by identity,
//    not by name), a regular file or nothing, in a folder that can be written.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccflutter::io {

/// A file's identity on its file system (device, inode; symbolic links followed): one file under
/// any of its names.
struct FileId {
  std::uint64_t device = 0, inode = 0;
  bool operator==(const FileId& o) const { return device == o.device && inode == o.inode; }
};
/// nullopt when `path` does not exist or cannot be examined.
std::optional<FileId> file_id(const std::string& path);

/// "<path>.tmp.<pid>": the temporary of an atomic write of `path` (same folder, so that the
/// rename is atomic; the pid tells a live writer's temporary from a dead one's).
std::string temporary_name(const std::string& path);

/// How much a write waits for the disk. Durable: the file is fsync'd before the rename and its
/// folder after (the result files and manifests: what the user keeps). Sealed: no fsync, for
/// files whose content checks itself (cache entries, parsed tables: after a power cut a torn
/// one is found by its size and seal and recomputed); on a VM disk an fsync took 8 to 27 ms,
/// two per cache entry were most of the wall time of a study of small cases.
enum class Durability { Durable, Sealed };

/// Write `bytes` atomically to `path`: written in full to temporary_name(path), (fsync'd,) renamed
/// over `path`(, the folder fsync'd, best effort). Throws IoError naming the file and the reason;
/// the temporary is removed then. `path` itself must not be a directory or a device (see
/// check_output_path): a rename replaces whatever has the name.
void write_file_atomically(const std::string& path, std::string_view bytes,
                           Durability durability = Durability::Durable);

/// Remove every registered temporary now: async-signal-safe (unlink only), for signal handlers
/// that end the process.
void remove_temporaries_in_progress() noexcept;

/// A temporary file being written, registered for remove_temporaries_in_progress() from its
/// construction until commit() or destruction (which removes the file unless committed).
class Temporary {
 public:
  explicit Temporary(std::string path);
  ~Temporary();
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  const std::string& path() const { return path_; }
  /// The file was renamed to its final name: forget it.
  void commit();

 private:
  std::string path_;
  int slot_ = -1;
  bool committed_ = false;
};

/// A regular file opened for reading. Opening never blocks (O_NONBLOCK: a FIFO is refused, not
/// waited for); anything but a regular file is an IoError naming it.
class ReadableFile {
 public:
  explicit ReadableFile(const std::string& path);
  ~ReadableFile();
  ReadableFile(const ReadableFile&) = delete;
  ReadableFile& operator=(const ReadableFile&) = delete;

  const std::string& path() const { return path_; }
  /// Size when opened [bytes].
  std::uint64_t size() const { return size_; }
  /// Exactly `n` bytes at `offset` (IoError if the file is shorter or unreadable).
  void read_at(std::uint64_t offset, void* buffer, std::size_t n) const;
  /// The whole file; IoError if it is larger than `max_bytes` (checked before reading).
  std::string read_all(std::size_t max_bytes) const;

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// What kind of thing `path` is, for messages: "", "a directory", "a FIFO", "a device", ...
/// ("" for a regular file or nothing).
std::string non_regular_kind(const std::string& path);

/// Check an output path before anything is computed (`what`: "result file", "depfile", ...;
/// `option`: how the user named it, "-o"). InputError (exit 2) if it is one of `inputs` (the
/// same file by identity, also through links or other spellings); IoError (exit 3) if it exists
/// and is not a regular file, or (when `probe`) its folder cannot be created or written: a
/// temporary is created there and removed at once, so that a full or read-only file system is
/// found now, not after hours of computing.
void check_output_path(const std::string& path, const std::string& what, const std::string& option,
                       const std::vector<std::string>& inputs, bool probe);

/// Whether a file can be created in folder `dir` (created if missing): "" if so, else the reason.
std::string folder_write_problem(const std::string& dir);

}  // namespace ccflutter::io
