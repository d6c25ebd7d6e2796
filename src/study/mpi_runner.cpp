#include "ccflutter/study/mpi_runner.hpp"

#include <algorithm>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "ccflutter/core/error.hpp"

#if CCFLUTTER_HAVE_MPI
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "ccflutter/study/case_key.hpp"
#endif

namespace ccflutter::study::mpi {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

[[maybe_unused]] int env_int(std::initializer_list<const char*> names, int fallback) {
  for (const char* n : names)
    if (const char* v = env(n)) {
      char* end = nullptr;
      const long x = std::strtol(v, &end, 10);
      if (end != v && *end == '\0' && x >= 0 && x < (1L << 30)) return static_cast<int>(x);
    }
  return fallback;
}

}  // namespace

bool launched() {
  return env("OMPI_COMM_WORLD_SIZE") || env("PMIX_RANK") || env("PMI_SIZE") || env("PMI_RANK");
}

#if !CCFLUTTER_HAVE_MPI

// ---- a build without MPI: no MPI calls, the launcher's environment only -----------------------

bool enabled() { return false; }

Session::Session() {
  if (!launched()) return;
  rank_ = env_int({"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}, 0);
  size_ = std::max(env_int({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"}, 1), rank_ + 1);
}

Session::~Session() = default;

Coordinator::Coordinator(const Session& session) : session_(session) {}
Coordinator::~Coordinator() = default;
std::vector<std::string> Coordinator::worker_problems() { return {}; }
void Coordinator::release() {}

RunReport Coordinator::run(const LoadedStudy&, const std::vector<PlannedCase>&, const RunOptions&,
                           const std::atomic<bool>&, const RunObserver&) {
  throw Error("this ccflutter is built without MPI (configure with -DCCFLUTTER_MPI=ON)");
}

void serve(const Session&, const LoadedStudy*, const std::string&, InputCache&, int) {}

#else

// ---- the MPI distributor ----------------------------------------------------------------------

namespace fs = std::filesystem;

namespace {

enum Tag : int { kTagStatus = 11, kTagRequest = 12, kTagWork = 13, kTagStop = 14, kTagDone = 15 };
/// What a DONE message says about its case.
enum DoneKind : std::int32_t {
  kEntryWritten = 0,  ///< ok; the case entry is in the entries folder under the case key
  kCaseFailed = 1,    ///< the case failed (message: why); never cached
  kWorkerError = 2,   ///< the worker could not deliver the case (message: why)
};

constexpr int kInternalErrorCode = 3;  // DESIGN §3

/// Little byte buffers for the messages (same binary on every rank: native layout).
class Packer {
 public:
  void i32(std::int32_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void rest(const std::string& s) { raw(s.data(), s.size()); }
  const char* data() const { return bytes_.data(); }
  int size() const { return static_cast<int>(bytes_.size()); }

 private:
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
  }
  std::vector<char> bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& bytes) : bytes_(bytes) {}
  std::int32_t i32() {
    std::int32_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string rest() {
    std::string s(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_), bytes_.end());
    pos_ = bytes_.size();
    return s;
  }

 private:
  void raw(void* p, std::size_t n) {
    if (pos_ + n > bytes_.size()) throw Error("MPI message shorter than its layout");
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
  }
  const std::vector<char>& bytes_;
  std::size_t pos_ = 0;
};

/// Receive the message `status` describes (from MPI_Iprobe/MPI_Probe).
std::vector<char> receive(const MPI_Status& status) {
  int n = 0;
  MPI_Status probe = status;
  MPI_Get_count(&probe, MPI_BYTE, &n);
  std::vector<char> bytes(static_cast<std::size_t>(std::max(n, 0)));
  MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

void send(int dest, int tag, const Packer& p) {
  MPI_Send(p.data(), p.size(), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

/// Poll without burning a core: MPI's blocking calls spin, and ranks may share cores.
void nap() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

stability::CaseResult failed_result(const LoadedStudy& study, int index, const std::string& why) {
  stability::CaseResult r;
  r.units = study.configs.at(static_cast<std::size_t>(index)).definition.units;
  r.status = stability::CaseStatus::Failed;
  r.message = why;
  return r;
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || !*name) return "host";
  std::string s(name);
  for (auto& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

/// The per-run folder for the entries of a run without a cache (".ccflutter-mpi-<host>-<pid>-<n>.tmp"
/// beside the output); removed with this object. Folders that killed runs of this host left
/// (their process is gone) are removed when the next one is made.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& output) {
    fs::path parent = fs::path(output).parent_path();
    if (parent.empty()) parent = ".";
    const std::string prefix = ".ccflutter-mpi-" + host_name() + "-";
    remove_stale(parent, prefix);
    const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = parent / fmt::format("{}{}-{:x}.tmp", prefix, ::getpid(), tick);
    std::error_code ec;
    fs::create_directories(path_, ec);
    if (ec)
      throw IoError(fmt::format("cannot create the MPI scratch folder '{}': {}", path_.string(),
                                ec.message()));
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  static void remove_stale(const fs::path& parent, const std::string& prefix) {
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.rfind(prefix, 0) != 0 || name.size() < 4 || name.substr(name.size() - 4) != ".tmp")
        continue;
      const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
      std::error_code e;
      if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM ||
          !it->is_directory(e))
        continue;
      fs::remove_all(it->path(), e);
    }
  }
  fs::path path_;
};

}  // namespace

bool enabled() { return true; }

Session::Session() {
  if (!launched()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    active_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  if (!active_) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

// ---- rank 0 -------------------------------------------------------------------------------------

Coordinator::Coordinator(const Session& session) : session_(session) {}

Coordinator::~Coordinator() { release(); }

std::vector<std::string> Coordinator::worker_problems() {
  if (gathered_) return problems_;
  gathered_ = true;
  int mine = 0;
  std::vector<int> codes(static_cast<std::size_t>(session_.size()), 0);
  MPI_Gather(&mine, 1, MPI_INT, codes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  for (int r = 1; r < session_.size(); ++r) {
    if (codes[static_cast<std::size_t>(r)] == 0) continue;
    MPI_Status status;
    MPI_Probe(r, kTagStatus, MPI_COMM_WORLD, &status);
    const auto bytes = receive(status);
    problems_.push_back(fmt::format("rank {}: {}", r, std::string(bytes.begin(), bytes.end())));
  }
  return problems_;
}

void Coordinator::release() {
  if (released_) return;
  worker_problems();
  int header[2] = {0, 0};  // {go, length of the entries folder}
  MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
  released_ = true;
}

RunReport Coordinator::run(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                           const RunOptions& options, const std::atomic<bool>& stop,
                           const RunObserver& observer) {
  if (released_) throw Error("MPI coordinator: the workers were already released");
  const auto problems = worker_problems();
  if (!problems.empty()) {
    release();
    std::string text;
    for (const auto& p : problems) text += "; " + p;
    throw IoError(fmt::format("{} of {} worker ranks could not load the study{}", problems.size(),
                              session_.size() - 1, text));
  }

  // Where the workers put the entries: the cache, or a scratch folder removed at the end.
  std::optional<ScratchFolder> scratch;
  if (options.cache_dir.empty()) scratch.emplace(options.output);
  const std::string entries =
      fs::absolute(scratch ? scratch->path() : fs::path(options.cache_dir)).string();

  std::map<int, std::size_t> slot_of_index;
  for (std::size_t i = 0; i < plan.size(); ++i) slot_of_index[plan[i].index] = i;

  const auto dispatch = [&](const std::vector<std::size_t>& to_run,
                            const std::function<void(ComputedCase)>& deliver,
                            const std::function<void()>& checkpoint) {
    fs::create_directories(entries);
    int header[2] = {1, static_cast<int>(entries.size())};
    MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
    std::string dir = entries;
    MPI_Bcast(dir.data(), header[1], MPI_CHAR, 0, MPI_COMM_WORLD);
    released_ = true;

    std::deque<std::size_t> queue(to_run.begin(), to_run.end());
    int unstopped = session_.size() - 1;  // workers not yet told STOP
    int in_flight = 0;                    // cases handed out, not yet DONE
    std::exception_ptr failure;
    bool checkpointed = false;
    while (unstopped > 0 || in_flight > 0) {
      if (stop.load() && !checkpointed && in_flight > 0) {
        // Stopped with cases still running: keep what is done now (mpirun follows its SIGTERM
        // with SIGKILL after a second), then wait for the running cases and write again.
        checkpointed = true;
        try {
          checkpoint();
        } catch (const std::exception& e) {
          observer.warning(fmt::format("cannot write the interim result file: {}", describe(e)));
        }
      }
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        nap();
        continue;
      }
      const int worker = status.MPI_SOURCE;
      const auto bytes = receive(status);
      if (status.MPI_TAG == kTagRequest) {
        if (stop.load() || failure || queue.empty()) {
          send(worker, kTagStop, Packer{});
          --unstopped;
        } else {
          const auto& p = plan[queue.front()];
          queue.pop_front();
          Packer work;
          work.i32(p.index);
          work.rest(p.key);
          send(worker, kTagWork, work);
          ++in_flight;
        }
        continue;
      }
      if (status.MPI_TAG != kTagDone) continue;  // nothing else is sent to rank 0 now
      --in_flight;
      try {
        Unpacker in(bytes);
        const int index = in.i32();
        const int kind = in.i32();
        const double seconds = in.f64();
        const std::string message = in.rest();
        const auto it = slot_of_index.find(index);
        if (it == slot_of_index.end())
          throw Error(fmt::format("rank {} reports case index {}, which is not planned", worker, index));
        const auto& p = plan[it->second];
        ComputedCase done;
        done.slot = it->second;
        done.seconds = seconds;
        if (kind == kEntryWritten) {
          const std::string path = cache_entry_path(entries, p.key);
          try {
            io::ResultCase entry = io::read_case_entry(path);
            if (entry.key != p.key)
              throw Error(fmt::format("holds key {}, not {}", entry.key.substr(0, 12), p.key.substr(0, 12)));
            done.result = std::move(entry.result);
            done.stored = !scratch.has_value();
          } catch (const std::exception& e) {
            done.result = failed_result(
                study, p.index,
                fmt::format("the case entry rank {} wrote is unreadable: {}", worker, describe(e)));
          }
          if (scratch) {
            std::error_code ec;
            fs::remove(path, ec);
          }
        } else {
          done.result = failed_result(study, p.index, message);
        }
        deliver(std::move(done));
      } catch (...) {
        if (!failure) failure = std::current_exception();  // stop handing out, drain, rethrow
      }
    }
    if (failure) std::rethrow_exception(failure);
  };
  return run_study_with(study, plan, options, observer, dispatch);
}

// ---- workers ------------------------------------------------------------------------------------

namespace {

struct Job {
  int index = 0;
  std::string key;
};

struct Finished {
  int index = 0;
  std::string key;
  stability::CaseResult result;
  double seconds = 0.0;
  std::optional<std::string> error;  ///< the worker could not compute or deliver it
};

void work(const Session& session, const LoadedStudy& study, InputCache& cache,
          const std::string& entries, int threads) {
  StructureCache structures;
  std::mutex mutex;
  std::condition_variable job_ready, case_done;
  std::deque<Job> jobs;
  std::deque<Finished> finished;
  bool closing = false;

  std::vector<std::thread> pool;
  const auto close_pool = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    job_ready.notify_all();
    for (auto& t : pool) t.join();
    pool.clear();
  };
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (;;) {
        Job job;
        {
          std::unique_lock<std::mutex> lock(mutex);
          job_ready.wait(lock, [&] { return closing || !jobs.empty(); });
          if (jobs.empty()) return;
          job = std::move(jobs.front());
          jobs.pop_front();
        }
        Finished f;
        f.index = job.index;
        f.key = job.key;
        const auto start = std::chrono::steady_clock::now();
        try {
          f.result = compute_case(study, job.index, structures);
        } catch (const std::exception& e) {  // compute_case reports failures; this is bad_alloc & co.
          f.error = fmt::format("rank {}: {}", session.rank(), describe(e));
        }
        f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        {
          std::lock_guard<std::mutex> lock(mutex);
          finished.push_back(std::move(f));
        }
        case_done.notify_one();
      }
    });

  // Only this thread calls MPI and writes HDF5.
  const auto report = [&](Finished& f) {
    Packer done;
    done.i32(f.index);
    std::string message;
    std::int32_t kind = kCaseFailed;
    if (f.error) {
      kind = kWorkerError;
      message = *f.error;
    } else if (f.result.status != stability::CaseStatus::Ok) {
      message = f.result.message;
    } else {
      try {
        const auto& c = study.study.cases.at(static_cast<std::size_t>(f.index));
        io::write_case_entry(cache_entry_path(entries, f.key),
                             make_result_case(c, f.key, std::move(f.result)));
        kind = kEntryWritten;
      } catch (const std::exception& e) {
        kind = kWorkerError;
        message = fmt::format("rank {} cannot store the result: {}", session.rank(), describe(e));
      }
    }
    done.i32(kind);
    done.f64(f.seconds);
    done.rest(message);
    send(0, kTagDone, done);
  };

  try {
    int in_flight = 0;
    bool requested = false, stopped = false;
    for (;;) {
      bool busy = false;
      std::deque<Finished> ready;
      {
        std::lock_guard<std::mutex> lock(mutex);
        ready.swap(finished);
      }
      for (auto& f : ready) {
        report(f);
        --in_flight;
        busy = true;
      }
      if (stopped && in_flight == 0) break;
      if (!stopped && !requested && in_flight < threads) {
        send(0, kTagRequest, Packer{});
        requested = true;
        busy = true;
      }
      if (requested) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (flag) {
          const auto bytes = receive(status);
          requested = false;
          busy = true;
          if (status.MPI_TAG == kTagStop) {
            stopped = true;
          } else if (status.MPI_TAG == kTagWork) {
            Unpacker in(bytes);
            Job job;
            job.index = in.i32();
            job.key = in.rest();
            ++in_flight;
            // The same inputs on every rank: check the key before computing.
            std::optional<std::string> problem;
            try {
              const auto& c = study.study.cases.at(static_cast<std::size_t>(job.index));
              const std::string mine = case_key(c.tree, cache);
              if (mine != job.key)
                problem = fmt::format(
                    "rank {} sees other inputs for case {} (key {}, rank 0: {}): did a file "
                    "change during the run, or differ between nodes?",
                    session.rank(), c.id, mine.substr(0, 12), job.key.substr(0, 12));
            } catch (const std::exception& e) {
              problem = fmt::format("rank {}: case {}: {}", session.rank(), job.index, describe(e));
            }
            if (problem) {
              std::lock_guard<std::mutex> lock(mutex);
              finished.push_back(Finished{job.index, job.key, {}, 0.0, problem});
            } else {
              {
                std::lock_guard<std::mutex> lock(mutex);
                jobs.push_back(std::move(job));
              }
              job_ready.notify_one();
            }
          }
        }
      }
      if (!busy) {
        std::unique_lock<std::mutex> lock(mutex);
        case_done.wait_for(lock, std::chrono::microseconds(500), [&] { return !finished.empty(); });
      }
    }
  } catch (...) {
    close_pool();
    throw;
  }
  close_pool();
}

}  // namespace

void serve(const Session& session, const LoadedStudy* study, const std::string& error,
           InputCache& cache, int threads) {
  int code = study ? 0 : 1;
  MPI_Gather(&code, 1, MPI_INT, nullptr, 0, MPI_INT, 0, MPI_COMM_WORLD);
  if (code != 0) {
    Packer text;
    text.rest(error.empty() ? std::string("cannot load the study") : error);
    send(0, kTagStatus, text);
  }
  int header[2] = {0, 0};
  MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
  if (header[0] == 0) return;  // released: nothing to compute
  std::string entries(static_cast<std::size_t>(header[1]), '\0');
  MPI_Bcast(entries.data(), header[1], MPI_CHAR, 0, MPI_COMM_WORLD);
  if (!study) MPI_Abort(MPI_COMM_WORLD, kInternalErrorCode);  // rank 0 never starts then
  try {
    work(session, *study, cache, entries, std::max(threads, 1));
  } catch (...) {
    MPI_Abort(MPI_COMM_WORLD, kInternalErrorCode);  // rank 0 would wait for this rank forever
  }
}

#endif

}  // namespace ccflutter::study::mpi
