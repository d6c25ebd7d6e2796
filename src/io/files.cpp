#include "ccflutter/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::io {

namespace fs = std::filesystem;

namespace {

std::string reason(int error) { return std::strerror(error); }

// ---- temporaries in progress, for signal handlers -------------------------------------------

// A fixed table (no allocation in the handler): a slot is Free, being Filled by its owner, or
// Ready (the handler may unlink its path). Only a few files are ever written at once.
constexpr int kSlots = 32;
constexpr std::size_t kMaxPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };
std::array<std::atomic<int>, kSlots> g_slot_state{};
char g_slot_path[kSlots][kMaxPath];

int register_temporary(const std::string& path) {
  if (path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slot_state[i].compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slot_path[i], path.c_str(), path.size() + 1);
      g_slot_state[i].store(kReady);
      return i;
    }
  }
  return -1;  // table full: the file is still removed on failure, only not by a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slot_state[slot].store(kFree);
}

// ---- low-level checked I/O ------------------------------------------------------------------

void write_all(int fd, const std::string& path, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, std::min<std::size_t>(left, std::size_t{1} << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(fmt::format("cannot write '{}': {}", path, reason(errno)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void sync_folder(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);  // best effort: some file systems refuse fsync of a folder
  ::close(fd);
}

const char* kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::optional<FileId> file_id(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileId{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

std::string temporary_name(const std::string& path) {
  return fmt::format("{}.tmp.{}", path, ::getpid());
}

// ---- Temporary --------------------------------------------------------------------------------

Temporary::Temporary(std::string path) : path_(std::move(path)), slot_(register_temporary(path_)) {}

Temporary::~Temporary() {
  if (!committed_) ::unlink(path_.c_str());
  unregister_temporary(slot_);
}

void Temporary::commit() {
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

void remove_temporaries_in_progress() noexcept {
  for (int i = 0; i < kSlots; ++i)
    if (g_slot_state[i].load() == kReady) ::unlink(g_slot_path[i]);
}

void write_file_atomically(const std::string& path, std::string_view bytes, Durability durability) {
  Temporary tmp(temporary_name(path));
  const int fd = ::open(tmp.path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(fmt::format("cannot write '{}': {}", path, reason(errno)));
  try {
    write_all(fd, path, bytes);
    if (durability == Durability::Durable && ::fsync(fd) != 0)
      throw IoError(fmt::format("cannot write '{}' (fsync): {}", path, reason(errno)));
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0)  // NFS and some others report write errors only here
    throw IoError(fmt::format("cannot write '{}' (close): {}", path, reason(errno)));
  if (::rename(tmp.path().c_str(), path.c_str()) != 0)
    throw IoError(fmt::format("cannot rename '{}' to '{}': {}", tmp.path(), path, reason(errno)));
  tmp.commit();
  if (durability == Durability::Durable) sync_folder(path);
}

// ---- ReadableFile -----------------------------------------------------------------------------

ReadableFile::ReadableFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw IoError(fmt::format("cannot open '{}': {}", path, reason(errno)));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    ::close(fd_);
    throw IoError(fmt::format("cannot read '{}': {}", path, reason(e)));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw IoError(fmt::format("cannot read '{}': it is {}, not a regular file", path, kind_of(st.st_mode)));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

ReadableFile::~ReadableFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ReadableFile::read_at(std::uint64_t offset, void* buffer, std::size_t n) const {
  auto* p = static_cast<char*>(buffer);
  while (n > 0) {
    const ssize_t got = ::pread(fd_, p, std::min<std::size_t>(n, std::size_t{1} << 30),
                                static_cast<off_t>(offset));
    if (got < 0) {
      if (errno == EINTR) continue;
      throw IoError(fmt::format("cannot read '{}': {}", path_, reason(errno)));
    }
    if (got == 0)
      throw IoError(fmt::format("cannot read '{}': it ended early (truncated while being read?)", path_));
    p += got;
    n -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
}

std::string ReadableFile::read_all(std::size_t max_bytes) const {
  if (size_ > max_bytes)
    throw IoError(fmt::format("'{}' is {} bytes, more than the {} bytes such a file can have", path_,
                              size_, max_bytes));
  std::string bytes(static_cast<std::size_t>(size_), '\0');
  read_at(0, bytes.data(), bytes.size());
  return bytes;
}

// ---- output paths -----------------------------------------------------------------------------

std::string non_regular_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  return kind_of(st.st_mode);
}

std::string folder_write_problem(const std::string& dir_name) {
  const fs::path dir = dir_name.empty() ? fs::path(".") : fs::path(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fmt::format("cannot create the folder '{}': {}", dir.string(), ec.message());
  if (!fs::is_directory(dir, ec)) return fmt::format("'{}' is not a folder", dir.string());
  const std::string probe = temporary_name((dir / ".ccflutter-write-test").string());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0 && errno != EEXIST)
    return fmt::format("cannot create files in '{}': {}", dir.string(), reason(errno));
  if (fd >= 0) ::close(fd);
  ::unlink(probe.c_str());
  return "";
}

void check_output_path(const std::string& path, const std::string& what, const std::string& option,
                       const std::vector<std::string>& inputs, bool probe) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw IoError(fmt::format("cannot write the {} '{}': it is a directory", what, path));
    if (!S_ISREG(st.st_mode))
      throw IoError(fmt::format("cannot write the {} '{}': it is {}, not a regular file (writing "
                                "would replace it); name a file",
                                what, path, kind_of(st.st_mode)));
    const FileId id{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
    for (const auto& input : inputs)
      if (file_id(input) == id)
        throw InputError(Diagnostic{
            "", 0, 0, option,
            fmt::format("'{}' is an input of this run ('{}'): writing the {} there would destroy "
                        "it; name another file",
                        path, input, what)});
  } else if (errno != ENOENT) {
    throw IoError(fmt::format("cannot write the {} '{}': {}", what, path, reason(errno)));
  }
  if (!probe) return;
  const fs::path parent = fs::path(path).parent_path();
  if (const std::string problem = folder_write_problem(parent.string()); !problem.empty())
    throw IoError(fmt::format("cannot write the {} '{}': {}", what, path, problem));
}

}  // namespace ccflutter::io
