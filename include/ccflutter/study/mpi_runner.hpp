#pragma once
// The MPI case distributor (the batch issue; DESIGN.md §1 study/): `mpirun -np K ccflutter run
// STUDY` runs the study on K processes. Rank 0 loads and plans the study as the threaded runner
// does (plan_study), reads the cached cases, hands the cases to compute out one at a time to the
// ranks that ask for work, and is the only rank that writes the result file and the id manifest.
// Ranks 1..K-1 (workers) load and validate the same study, compute each case they are given with
// compute_case (the threaded runner's function, -j threads per worker, default 1), write its case
// entry (io::write_case_entry: atomic, one file per case key, safe with several writers) into the
// cache folder, or into a per-run scratch folder next to the output under --no-cache, and tell
// rank 0 "done index, status"; a failed case (never cached) travels as its message. Rank 0 reads
// the entries back and assembles the result file in index order: bit-identical to the threaded
// output of the same study (only the created_utc and command_line root attributes differ).
//
// Messages (MPI_COMM_WORLD, MPI_BYTE): a worker sends REQUEST when it has a free thread, rank 0
// answers WORK (case index, case key) or STOP; the worker later sends DONE (index, kind, seconds,
// message). Rank 0 stops handing out work when `stop` is set (SIGINT/SIGTERM) and waits for the
// cases that are running. With K = 1, or when not started by an MPI launcher, nothing here is used:
// the threaded runner runs. In a build without MPI (CCFLUTTER_MPI=OFF) this file has no MPI in it:
// Session only reads the launcher's environment and enabled() is false.

#include <atomic>
#include <string>
#include <vector>

#include "ccflutter/study/runner.hpp"

namespace ccflutter::study::mpi {

/// This build has the MPI distributor (CCFLUTTER_MPI=ON).
bool enabled();

/// The process was started by an MPI launcher (mpirun/mpiexec, srun): its environment has
/// OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE.
bool launched();

/// MPI for the life of the object: MPI_Init_thread (MPI_THREAD_FUNNELED) when built with MPI and
/// launched(), MPI_Finalize in the destructor. Otherwise no MPI calls; rank() and size() then come
/// from the launcher's environment (0 and 1 when not launched).
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// MPI was initialised by this object.
  bool active() const { return active_; }

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

/// Rank 0 of an MPI run with workers (Session::size() > 1, enabled()). Create it before loading
/// the study: the workers wait for it. If run() is never called (invalid input, a dry run, an
/// exception), the destructor releases the workers, which then return without computing.
class Coordinator {
 public:
  explicit Coordinator(const Session& session);
  ~Coordinator();
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  /// Waits for every worker to load the study; the problems of those that could not
  /// ("rank 2: <message>"), empty when all did. Called at most once (run() calls it if needed).
  std::vector<std::string> worker_problems();

  /// run_study on the workers: same plan, options, stop flag and observer (called on this thread).
  /// Throws Error if a worker could not load the study.
  RunReport run(const LoadedStudy& study, const std::vector<PlannedCase>& plan,
                const RunOptions& options, const std::atomic<bool>& stop,
                const RunObserver& observer);

 private:
  // Unused in a build without MPI, where every member function throws.
  [[maybe_unused]] const Session& session_;
  [[maybe_unused]] bool gathered_ = false;
  [[maybe_unused]] bool released_ = false;
  std::vector<std::string> problems_;
  void release();
};

/// A worker (rank > 0): tell rank 0 whether the study loaded (`study` null and `error` set when
/// it did not), then compute the cases rank 0 hands out, `threads` at a time, until it says stop.
/// `cache` is the InputCache the study was loaded with (case keys are checked against rank 0's).
/// Prints nothing; an unexpected failure after the start aborts the MPI job (exit code 3).
void serve(const Session& session, const LoadedStudy* study, const std::string& error,
           InputCache& cache, int threads);

}  // namespace ccflutter::study::mpi
