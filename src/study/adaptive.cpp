// Search and refine studies (study/adaptive.hpp, docs/CONFIG.md): tasks, rounds of ordinary
// cases, the design tables and the result file.
#include "ccflutter/study/adaptive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "ccflutter/io/outcome_table.hpp"
#include "ccflutter/study/conditions.hpp"

namespace ccflutter::study {

namespace adaptive_impl {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------ evaluating rounds of cases

/// Validates, keys, reads from the cache or computes a round of cases (the runner's compute_case
/// on a oneTBB arena, results delivered to this thread, which alone reads and writes HDF5).
class Evaluator {
 public:
  Evaluator(const LoadedStudy& study, const RunOptions& options, InputCache& cache,
            const std::atomic<bool>& stop, const RunObserver& observer, RunReport& report)
      : study_(study), options_(options), cache_(cache), stop_(stop), observer_(observer),
        report_(report) {
    plan_options_ = options;
    plan_options_.shard_index = 0;  // the tasks are sharded, not the cases of a round
    plan_options_.shard_count = 1;
  }

  /// A round: its cases validated together (InputError before anything is computed), keyed.
  struct Round {
    LoadedStudy cases;  // index = position in the round
    std::vector<int> global_index;
    std::vector<PlannedCase> plan;
  };

  Round prepare(std::vector<StudyCase> cases) {
    Round r;
    Study& s = r.cases.study;
    s.name = study_.study.name;
    s.path = study_.study.path;
    s.is_study = study_.study.is_study;
    s.swept_keys = study_.study.swept_keys;
    std::vector<Diagnostic> problems;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      r.global_index.push_back(cases[i].index);
      cases[i].index = static_cast<int>(i);
      try {
        r.cases.configs.push_back(parse_case_config(cases[i].tree, cache_));
      } catch (const InputError& e) {
        for (const auto& d : e.diagnostics())
          problems.push_back(Diagnostic{d.file, d.line, d.column, d.key_path,
                                        fmt::format("{} (case {})", d.message, cases[i].id)});
        r.cases.configs.emplace_back();
      }
    }
    if (!problems.empty()) throw InputError(problems);
    s.cases = std::move(cases);
    r.plan = plan_study(r.cases, plan_options_, cache_);
    return r;
  }

  /// The outcome of every case of the round, in order; nullopt for a case `stop` left undone.
  std::vector<std::optional<io::ResultCase>> run(const Round& round) {
    const std::size_t n = round.plan.size();
    std::vector<std::optional<io::ResultCase>> out(n);
    std::vector<std::size_t> to_run;
    for (std::size_t i = 0; i < n; ++i) {
      if (stop_.load()) return out;  // a signal while reading the cache: the rest stays undone
      const PlannedCase& p = round.plan[i];
      if (p.run || !read_cached(round, i, out[i])) to_run.push_back(i);
    }
    observer_.started(static_cast<int>(n), static_cast<int>(to_run.size()));
    compute(round, to_run, out);
    return out;
  }

 private:
  io::ResultCase result_case(const Round& round, std::size_t i, stability::CaseResult result) const {
    StudyCase c = round.cases.study.cases[i];
    c.index = round.global_index[i];
    io::ResultCase out = make_result_case(c, round.plan[i].key, std::move(result));
    out.conditions = case_conditions(round.cases.configs[i].definition);
    return out;
  }

  bool read_cached(const Round& round, std::size_t i, std::optional<io::ResultCase>& out) {
    const PlannedCase& p = round.plan[i];
    const std::string path = cache_entry_path(options_.cache_dir, p.key);
    try {
      io::ResultCase entry = io::read_case_entry(path);
      if (entry.key != p.key)
        throw io::ResultFileError(fmt::format("{}: holds the case of key {}", path, entry.key));
      out = result_case(round, i, std::move(entry.result));
      out->software_version = entry.software_version;  // a cached case keeps the provenance
      out->git_commit = entry.git_commit;              // of its computation
      ++report_.cached;
      return true;
    } catch (const std::exception& e) {
      observer_.warning(fmt::format("cache entry of case {} ({}) is unreadable, recomputing: {}",
                                    p.id, p.key.substr(0, 12), describe(e)));
      return false;
    }
  }

  void compute(const Round& round, const std::vector<std::size_t>& to_run,
               std::vector<std::optional<io::ResultCase>>& out) {
    if (to_run.empty()) return;
    if (!options_.cache_dir.empty()) make_cache_folder();
    struct Done {
      std::size_t slot;
      stability::CaseResult result;
      double seconds;
    };
    const int threads = options_.threads > 0 ? options_.threads : tbb::info::default_concurrency();
    tbb::concurrent_bounded_queue<Done> queue;
    std::atomic<std::size_t> next{0};
    constexpr std::size_t kEnd = std::numeric_limits<std::size_t>::max();
    std::thread workers([&] {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        tbb::task_group group;
        for (int t = 0; t < threads; ++t)
          group.run([&] {
            for (;;) {
              if (stop_.load()) return;
              const std::size_t k = next.fetch_add(1);
              if (k >= to_run.size()) return;
              const auto start = std::chrono::steady_clock::now();
              auto result = compute_case(round.cases, static_cast<int>(to_run[k]), structures_);
              const double seconds =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              queue.push(Done{to_run[k], std::move(result), seconds});
            }
          });
        group.wait();
      });
      queue.push(Done{kEnd, {}, 0.0});
    });
    for (;;) {
      Done done;
      queue.pop(done);
      if (done.slot == kEnd) break;
      const bool ok = done.result.status == stability::CaseStatus::Ok;
      const PlannedCase& p = round.plan[done.slot];
      out[done.slot] = result_case(round, done.slot, std::move(done.result));
      if (ok && !options_.cache_dir.empty()) {
        try {
          io::write_case_entry(cache_entry_path(options_.cache_dir, p.key), *out[done.slot]);
        } catch (const std::exception& e) {
          observer_.warning(fmt::format("cannot cache case {}: {}", p.id, describe(e)));
        }
      }
      ++report_.computed;
      if (!ok) ++report_.failed;
      PlannedCase shown = p;
      shown.index = round.global_index[done.slot];
      observer_.finished(shown, out[done.slot]->result, done.seconds);
    }
    workers.join();
  }

  void make_cache_folder() const {
    std::error_code ec;
    fs::create_directories(options_.cache_dir, ec);
    if (ec || !fs::is_directory(options_.cache_dir))
      throw IoError(fmt::format("cannot create the cache folder '{}': {}", options_.cache_dir,
                                ec ? ec.message() : "a file of that name exists"));
  }

  const LoadedStudy& study_;
  const RunOptions& options_;
  RunOptions plan_options_;
  InputCache& cache_;
  const std::atomic<bool>& stop_;
  const RunObserver& observer_;
  RunReport& report_;
  StructureCache structures_;  // shared by every round: a search over tail or blowing reuses it
};

// ------------------------------------------------------------------ tasks

/// One evaluation of a task.
struct Point {
  double x = kNaN;
  std::optional<io::ResultCase> result;  // empty: not computed (stopped)
  bool failed() const {
    return result && result->result.status != stability::CaseStatus::Ok;
  }
};

/// A combination of the other swept parameters, solved on its own.
struct Task {
  int number = 0;
  std::string id;      // in the tables: the combination's case id, or the study name
  std::string prefix;  // of its evaluation case ids ("" when no other parameter is swept)
  std::vector<std::pair<std::string, std::string>> others;  // other swept key -> YAML text
  const StudyCase* model = nullptr;  // the case evaluations are made from
  std::vector<Point> points;         // every evaluation, in order
  int evaluations = 0;               // cases made for this task (their index offsets)
  std::string status = "done", message;
  bool stopped = false;
};

std::string short_name(const std::string& key, const std::vector<std::string>& others) {
  const auto dot = key.rfind('.');
  const std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  for (const auto& o : others) {
    const auto d = o.rfind('.');
    if (o != key && (d == std::string::npos ? o : o.substr(d + 1)) == last) return key;
  }
  return last;
}

/// A value as case ids and YAML show it: 12 significant digits, shortest form.
double rounded(double x) { return std::stod(fmt::format("{:.12g}", x)); }

/// The case that evaluates `task` at parameter value x.
StudyCase evaluation_case(const Task& task, const std::string& parameter, const std::string& label,
                          double x, int index) {
  StudyCase c;
  c.index = index;
  c.labels = task.model->labels;
  c.tree = task.model->tree;
  const Value v = Value::number(x);
  set_path(c.tree, parameter, v);
  bool replaced = false;
  for (const auto& [k, value] : task.model->parameters) {
    if (k == parameter) {
      c.parameters.emplace_back(k, v);
      replaced = true;
    } else {
      c.parameters.emplace_back(k, value);
    }
  }
  if (!replaced) c.parameters.emplace_back(parameter, v);
  c.id = sanitize_id(fmt::format("{}{}{}={}", task.prefix, task.prefix.empty() ? "" : "_", label,
                                 format_number(x)));
  return c;
}

/// Columns naming a task: task, task_id, then the other swept parameters.
void task_columns(std::vector<io::TableColumn>& columns, const std::vector<std::string>& others) {
  using K = io::TableColumn::Kind;
  columns.push_back({"task", "", K::Integer, {}, {}});
  columns.push_back({"task_id", "", K::Text, {}, {}});
  for (const auto& key : others) columns.push_back({key, "config", K::Text, {}, {}});
}

void put_task(std::vector<io::TableColumn>& columns, const Task& t) {
  columns[0].numbers.push_back(t.number);
  columns[1].texts.push_back(t.id);
  for (std::size_t k = 0; k < t.others.size(); ++k) columns[2 + k].texts.push_back(t.others[k].second);
}

/// Swept-parameter columns whose every value is a plain number become numbers.
void numeric_parameters(io::OutcomeTable& t) {
  for (auto& c : t.columns) {
    if (c.units != "config" || c.kind != io::TableColumn::Kind::Text) continue;
    std::vector<double> numbers;
    for (const auto& s : c.texts)
      if (auto x = io::plain_number(s)) numbers.push_back(*x);
    if (numbers.size() != c.texts.size()) continue;
    c.kind = io::TableColumn::Kind::Number;
    c.numbers = std::move(numbers);
    c.texts.clear();
  }
}

io::OutcomeTable tasks_table(const std::vector<Task*>& tasks, const std::vector<std::string>& others,
                             std::size_t total,
                             std::vector<std::pair<std::string, std::string>> attributes) {
  using K = io::TableColumn::Kind;
  io::OutcomeTable t;
  t.name = "tasks";
  task_columns(t.columns, others);
  const std::size_t base = t.columns.size();
  t.columns.push_back({"status", "", K::Text, {}, {}});
  t.columns.push_back({"evaluations", "", K::Integer, {}, {}});
  t.columns.push_back({"message", "", K::Text, {}, {}});
  for (const Task* task : tasks) {
    put_task(t.columns, *task);
    t.columns[base].texts.push_back(task->status);
    t.columns[base + 1].numbers.push_back(task->evaluations);
    t.columns[base + 2].texts.push_back(task->message);
  }
  attributes.emplace_back("tasks", std::to_string(total));
  t.attributes = std::move(attributes);
  numeric_parameters(t);
  return t;
}

std::vector<std::string> other_keys(const Study& s, const std::string& parameter) {
  std::vector<std::string> out;
  for (const auto& k : s.swept_keys)
    if (k != parameter) out.push_back(k);
  return out;
}

// ------------------------------------------------------------------ search

struct SearchRoot {
  double lo = kNaN, hi = kNaN, f_lo = kNaN, f_hi = kNaN;  // scan bracket
  std::optional<BrentSolver> solver;
  std::size_t pending = 0;  // point index of the evaluation in progress
  bool waiting = false;
  std::string status;  // "" while solving; found | discontinuous | failed | max_evaluations | interrupted
  double x = kNaN, fx = kNaN, other = kNaN, f_other = kNaN;  // result: estimate and bracket end
};

struct SearchTask : Task {
  std::vector<SearchRoot> roots;
  bool scanned = false;
  double outcome_min = kNaN, outcome_max = kNaN;
  int missing = 0;  // scan points without a value (no such event, failed)
};

class Search {
 public:
  Search(const LoadedStudy& study, const SearchSpec& spec, const RunOptions& options)
      : study_(study), spec_(spec), label_(short_name(spec.parameter, study.study.swept_keys)) {
    const auto& cases = study.study.cases;
    for (std::size_t t = 0; t < cases.size(); ++t) {
      if (static_cast<int>(t) % options.shard_count != options.shard_index) continue;
      SearchTask task;
      task.number = static_cast<int>(t);
      task.id = task.prefix = cases[t].id;
      task.model = &cases[t];
      for (const auto& [k, v] : cases[t].parameters) task.others.emplace_back(k, v.is_scalar() ? v.text() : canonical(v));
      tasks_.push_back(std::move(task));
    }
  }

  /// The next round's cases (empty: every task is done).
  std::vector<StudyCase> propose() {
    requests_.clear();
    std::vector<StudyCase> cases;
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      SearchTask& task = tasks_[t];
      if (task.stopped) continue;
      if (!task.scanned) {
        for (int i = 0; i < spec_.scan; ++i) ask(t, scan_point(i), cases);
        continue;
      }
      for (std::size_t r = 0; r < task.roots.size(); ++r) {
        SearchRoot& root = task.roots[r];
        if (!root.status.empty() || !root.solver) continue;
        // A point evaluated before (the root finder may return to one) is told at once.
        for (const Point* seen = known(task, root.solver->next()); seen && !root.solver->converged();
             seen = known(task, root.solver->next()))
          root.solver->tell(value(*seen));
        if (root.solver->converged()) {
          finish(root, "");
          continue;
        }
        if (task.evaluations >= spec_.max_evaluations) {
          finish(root, "max_evaluations");
          continue;
        }
        root.pending = ask(t, root.solver->next(), cases);
        root.waiting = true;
      }
    }
    return cases;
  }

  /// The outcomes of the round `propose` made, in its order.
  void receive(std::vector<std::optional<io::ResultCase>> results) {
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto [t, p] = requests_[k];
      tasks_[t].points[p].result = std::move(results[k]);
    }
    for (auto& task : tasks_) {
      if (task.stopped) continue;
      if (!task.scanned) {
        bracket(task);
        continue;
      }
      for (auto& root : task.roots) {
        if (!root.waiting) continue;
        root.waiting = false;
        const Point& point = task.points[root.pending];
        if (!point.result) {
          task.stopped = true;
          continue;
        }
        if (point.failed()) {
          task.message = fmt::format("evaluation at {} = {} failed: {}", spec_.parameter,
                                     format_number(point.x), point.result->result.message);
          finish(root, "failed");
          continue;
        }
        root.solver->tell(value(point));
        if (root.solver->converged()) finish(root, "");
      }
    }
  }

  /// Every evaluated case, the design tables.
  void finish_file(io::ResultFile& file, bool interrupted) {
    for (auto& task : tasks_) {
      bool cut = false;
      for (auto& root : task.roots)
        if (root.status.empty()) {
          finish(root, "interrupted");
          cut = true;
        }
      if (cut || task.stopped || (interrupted && !task.scanned)) task.status = "interrupted";
      else if (std::any_of(task.points.begin(), task.points.end(),
                           [](const Point& p) { return p.failed(); }))
        task.status = "failed";
    }
    std::vector<Task*> tasks;
    for (auto& t : tasks_) tasks.push_back(&t);
    const auto others = other_keys(study_.study, spec_.parameter);
    file.design_tables.push_back(
        tasks_table(tasks, others, study_.study.cases.size(), attributes()));
    file.design_tables.push_back(results_table(others));
    for (auto& task : tasks_)  // last: the tables name the cases
      for (auto& p : task.points)
        if (p.result) file.cases.push_back(std::move(*p.result));
  }

 private:
  double scan_point(int i) const {
    if (i == 0) return spec_.low;
    if (i == spec_.scan - 1) return spec_.high;
    const double u = static_cast<double>(i) / (spec_.scan - 1);
    return rounded(spec_.log_scale ? spec_.low * std::pow(spec_.high / spec_.low, u)
                                   : spec_.low + (spec_.high - spec_.low) * u);
  }

  /// An evaluated point of the task at exactly x with a value (not failed), or null.
  const Point* known(const SearchTask& task, double x) const {
    for (const auto& p : task.points)
      if (p.x == x && p.result && !p.failed()) return &p;
    return nullptr;
  }

  /// Add the evaluation of task t at x; its point index.
  std::size_t ask(std::size_t t, double x, std::vector<StudyCase>& cases) {
    SearchTask& task = tasks_[t];
    const int index = task.number * spec_.max_evaluations + task.evaluations++;
    cases.push_back(evaluation_case(task, spec_.parameter, label_, x, index));
    task.points.push_back(Point{x, std::nullopt});
    requests_.emplace_back(t, task.points.size() - 1);
    return task.points.size() - 1;
  }

  /// outcome - target; a missing onset counts as +infinity (no onset below the last airspeed),
  /// any other missing value as NaN (no crossing is bracketed across it).
  double value(const Point& p) const {
    if (!p.result || p.failed()) return kNaN;
    const double x = io::case_outcome(*p.result, spec_.outcome, spec_.mode);
    if (std::isnan(x)) return spec_.missing_is_above ? kInf : kNaN;
    return x - spec_.target;
  }

  void bracket(SearchTask& task) {
    if (std::any_of(task.points.begin(), task.points.end(), [](const Point& p) { return !p.result; })) {
      task.stopped = true;
      return;
    }
    task.scanned = true;
    std::vector<double> f;
    for (const auto& p : task.points) {
      f.push_back(value(p));
      const double outcome = f.back() + spec_.target;
      if (!std::isfinite(outcome)) {
        ++task.missing;
        continue;
      }
      task.outcome_min = std::isnan(task.outcome_min) ? outcome : std::min(task.outcome_min, outcome);
      task.outcome_max = std::isnan(task.outcome_max) ? outcome : std::max(task.outcome_max, outcome);
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i] == 0) {  // the target exactly at a scan point
        SearchRoot root;
        root.lo = root.hi = task.points[i].x;
        root.f_lo = root.f_hi = 0;
        root.x = root.other = task.points[i].x;
        root.fx = root.f_other = 0;
        root.status = "found";
        task.roots.push_back(root);
      }
      if (i + 1 < f.size() && ((f[i] < 0 && f[i + 1] > 0) || (f[i] > 0 && f[i + 1] < 0))) {
        SearchRoot root;
        root.lo = task.points[i].x;
        root.hi = task.points[i + 1].x;
        root.f_lo = f[i];
        root.f_hi = f[i + 1];
        root.solver.emplace(root.lo, f[i], root.hi, f[i + 1], spec_.tolerance,
                            spec_.absolute_tolerance);
        if (root.solver->converged()) finish(root, "");
        task.roots.push_back(std::move(root));
      }
    }
    for (const auto& p : task.points)
      if (p.failed() && task.message.empty())
        task.message = fmt::format("scan case {} failed: {}", p.result->id, p.result->result.message);
  }

  void finish(SearchRoot& root, const std::string& status) {
    if (root.solver) {
      root.x = root.solver->root();
      root.fx = root.solver->f_root();
      root.other = root.solver->other_end();
      root.f_other = root.solver->f_other_end();
    }
    if (!status.empty()) {
      root.status = status;
      return;
    }
    // Converged. An end without a value (no onset up to the last airspeed) means the bracket
    // closed on where the event leaves the airspeed range, not on the target.
    if (!std::isfinite(root.fx) || !std::isfinite(root.f_other)) {
      root.status = "beyond_airspeed_range";
      return;
    }
    // A bracket that shrank far below the scan's but whose ends still differ by most of the scan
    // bracket's outcome difference holds a jump, not a crossing.
    const double span0 = std::abs(root.f_hi - root.f_lo);
    const double span = std::abs(root.fx - root.f_other);
    const double shrink = std::abs(root.other - root.x) / std::abs(root.hi - root.lo);
    root.status = shrink < 0.1 && !(span <= 0.5 * span0) ? "discontinuous" : "found";
  }

  std::vector<std::pair<std::string, std::string>> attributes() const {
    return {{"kind", "search"},
            {"parameter", spec_.parameter},
            {"outcome", spec_.outcome},
            {"mode", spec_.mode},
            {"target", format_number(spec_.target)},
            {"range_low", format_number(spec_.low)},
            {"range_high", format_number(spec_.high)},
            {"scan", std::to_string(spec_.scan)},
            {"scale", spec_.log_scale ? "log" : "linear"},
            {"tolerance", format_number(spec_.tolerance)},
            {"absolute_tolerance", format_number(spec_.absolute_tolerance)},
            {"max_evaluations", std::to_string(spec_.max_evaluations)},
            {"missing_is_above", spec_.missing_is_above ? "1" : "0"}};
  }

  std::string case_at(const SearchTask& task, double x) const {
    for (const auto& p : task.points)
      if (p.x == x && p.result) return p.result->id;
    return "";
  }

  io::OutcomeTable results_table(const std::vector<std::string>& others) const {
    using K = io::TableColumn::Kind;
    io::OutcomeTable t;
    t.name = "search";
    task_columns(t.columns, others);
    const std::size_t base = t.columns.size();
    const std::vector<std::pair<const char*, K>> columns = {
        {"status", K::Text},          {"root", K::Integer},          {"roots", K::Integer},
        {"critical_value", K::Number}, {"bracket_low", K::Number},    {"bracket_high", K::Number},
        {"outcome_at_critical", K::Number}, {"outcome_low", K::Number}, {"outcome_high", K::Number},
        {"slope", K::Integer},        {"outcome_min", K::Number},    {"outcome_max", K::Number},
        {"scan_missing", K::Integer}, {"evaluations", K::Integer},   {"critical_case_id", K::Text}};
    for (const auto& [name, kind] : columns) {
      const std::string n = name;
      const bool parameter = n == "critical_value" || n == "bracket_low" || n == "bracket_high";
      const bool outcome = n.rfind("outcome", 0) == 0;
      t.columns.push_back({n, parameter ? "parameter" : outcome ? "outcome" : "", kind, {}, {}});
    }
    for (const auto& task : tasks_) {
      const std::size_t rows = std::max<std::size_t>(task.roots.size(), 1);
      for (std::size_t r = 0; r < rows; ++r) {
        put_task(t.columns, task);
        const SearchRoot* root = task.roots.empty() ? nullptr : &task.roots[r];
        const bool found = root && std::isfinite(root->x);
        const double lo = found ? std::min(root->x, root->other) : kNaN;
        const double hi = found ? std::max(root->x, root->other) : kNaN;
        auto outcome = [&](double f) { return std::isfinite(f) ? f + spec_.target : kNaN; };
        const double f_lo = !found ? kNaN : root->x <= root->other ? root->fx : root->f_other;
        const double f_hi = !found ? kNaN : root->x <= root->other ? root->f_other : root->fx;
        const bool scan_failed = std::any_of(task.points.begin(), task.points.end(),
                                             [](const Point& p) { return p.failed(); });
        const std::string status = root           ? root->status
                                   : task.stopped ? "interrupted"
                                   : scan_failed  ? "failed"  // the crossing may lie at a failed case
                                                  : "not_bracketed";
        std::size_t k = base;
        t.columns[k++].texts.push_back(status);
        t.columns[k++].numbers.push_back(root ? static_cast<double>(r + 1) : 0.0);
        t.columns[k++].numbers.push_back(static_cast<double>(task.roots.size()));
        t.columns[k++].numbers.push_back(found ? root->x : kNaN);
        t.columns[k++].numbers.push_back(lo);
        t.columns[k++].numbers.push_back(hi);
        t.columns[k++].numbers.push_back(found ? outcome(root->fx) : kNaN);
        t.columns[k++].numbers.push_back(outcome(f_lo));
        t.columns[k++].numbers.push_back(outcome(f_hi));
        t.columns[k++].numbers.push_back(
            !root ? kNaN : root->f_hi > root->f_lo ? 1.0 : root->f_hi < root->f_lo ? -1.0 : 0.0);
        t.columns[k++].numbers.push_back(task.outcome_min);
        t.columns[k++].numbers.push_back(task.outcome_max);
        t.columns[k++].numbers.push_back(task.missing);
        t.columns[k++].numbers.push_back(task.evaluations);
        t.columns[k++].texts.push_back(found ? case_at(task, root->x) : "");
      }
    }
    t.attributes = attributes();
    numeric_parameters(t);
    return t;
  }

  const LoadedStudy& study_;
  const SearchSpec& spec_;
  std::string label_;
  std::vector<SearchTask> tasks_;
  std::vector<std::pair<std::size_t, std::size_t>> requests_;  // (task, point) per proposed case
};

// ------------------------------------------------------------------ refine

/// Which events a case has: "mode:kind" of every crossing, sorted (a failed case: "failed").
std::vector<std::string> events_of(const io::ResultCase& c) {
  if (c.result.status != stability::CaseStatus::Ok) return {"failed"};
  std::vector<std::string> out;
  for (const auto& x : c.result.crossings)
    out.push_back(fmt::format("{}:{}", x.mode, stability::to_string(x.kind)));
  std::sort(out.begin(), out.end());
  return out;
}

/// "+2B:flutter_onset -1B:divergence_onset": what is in b and not in a (+), and the reverse (-).
std::string change_between(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::string> gained, lost, out;
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(gained));
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(lost));
  for (const auto& g : gained) out.push_back("+" + g);
  for (const auto& l : lost) out.push_back("-" + l);
  return fmt::format("{}", fmt::join(out, " "));
}

struct Interval {
  std::size_t low, high;  // point indices, x(low) < x(high)
  std::size_t pending = 0;
  bool waiting = false;
  std::string status;  // "" while refining; located | failed | max_evaluations | interrupted
};

struct RefineTask : Task {
  std::vector<std::size_t> order;  // point indices by x (base and refinements)
  std::vector<Interval> intervals;
  double tolerance = 0;
};

class Refine {
 public:
  Refine(const LoadedStudy& study, const RefineSpec& spec, const RunOptions& options)
      : study_(study), spec_(spec), others_(other_keys(study.study, spec.parameter)),
        label_(short_name(spec.parameter, study.study.swept_keys)) {
    std::map<std::vector<std::pair<std::string, std::string>>, std::size_t> task_of;
    std::vector<RefineTask> all;
    for (const auto& c : study.study.cases) {
      std::vector<std::pair<std::string, std::string>> others;
      std::vector<std::string> id_parts;
      double x = kNaN;
      for (const auto& [k, v] : c.parameters) {
        const std::string text = v.is_scalar() ? v.text() : canonical(v);
        if (k == spec.parameter) {
          x = *v.as_number();
          continue;
        }
        others.emplace_back(k, text);
        id_parts.push_back(fmt::format("{}={}", short_name(k, study.study.swept_keys), text));
      }
      auto [it, fresh] = task_of.emplace(others, all.size());
      if (fresh) {
        RefineTask t;
        t.number = static_cast<int>(all.size());
        t.prefix = id_parts.empty() ? "" : sanitize_id(fmt::format("{}", fmt::join(id_parts, "_")));
        t.id = id_parts.empty() ? sanitize_id(study.study.name) : t.prefix;
        t.others = others;
        t.model = &c;
        all.push_back(std::move(t));
      }
      base_.emplace_back(it->second, &c, x);
    }
    total_ = all.size();
    for (auto& t : all)
      if (t.number % options.shard_count == options.shard_index) {
        number_to_slot_[t.number] = tasks_.size();
        tasks_.push_back(std::move(t));
      }
  }

  std::vector<StudyCase> propose() {
    requests_.clear();
    std::vector<StudyCase> cases;
    if (!based) {  // round 1: the sweep's own cases of this shard's tasks
      based = true;
      for (const auto& [task, c, x] : base_) {
        const auto slot = number_to_slot_.find(static_cast<int>(task));
        if (slot == number_to_slot_.end()) continue;
        RefineTask& t = tasks_[slot->second];
        t.points.push_back(Point{x, std::nullopt});
        requests_.emplace_back(slot->second, t.points.size() - 1);
        cases.push_back(*c);
      }
      return cases;
    }
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      RefineTask& task = tasks_[t];
      if (task.stopped) continue;
      for (auto& in : task.intervals) {
        if (!in.status.empty()) continue;
        const double lo = task.points[in.low].x, hi = task.points[in.high].x;
        if (hi - lo <= task.tolerance) {
          in.status = "located";
          continue;
        }
        if (task.evaluations >= spec_.max_evaluations) {
          in.status = "max_evaluations";
          continue;
        }
        const double mid = rounded(0.5 * (lo + hi));
        if (!(mid > lo && mid < hi)) {  // no number between them at 12 digits
          in.status = "located";
          continue;
        }
        const int index = static_cast<int>(study_.study.cases.size()) +
                          task.number * spec_.max_evaluations + task.evaluations++;
        cases.push_back(evaluation_case(task, spec_.parameter, label_, mid, index));
        task.points.push_back(Point{mid, std::nullopt});
        requests_.emplace_back(t, task.points.size() - 1);
        in.pending = task.points.size() - 1;
        in.waiting = true;
      }
    }
    return cases;
  }

  void receive(std::vector<std::optional<io::ResultCase>> results) {
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto [t, p] = requests_[k];
      tasks_[t].points[p].result = std::move(results[k]);
    }
    for (auto& task : tasks_) {
      if (task.stopped) continue;
      if (task.intervals.empty() && task.order.empty()) {
        start(task);
        continue;
      }
      std::vector<Interval> next;
      for (auto& in : task.intervals) {
        if (!in.waiting) {
          next.push_back(in);
          continue;
        }
        in.waiting = false;
        const Point& mid = task.points[in.pending];
        if (!mid.result) {
          task.stopped = true;
          next.push_back(in);
          continue;
        }
        if (mid.failed()) {
          in.status = "failed";
          task.message = fmt::format("refinement case {} failed: {}", mid.result->id,
                                     mid.result->result.message);
          next.push_back(in);
          continue;
        }
        const auto e_mid = events_of(*mid.result);
        if (e_mid != events_of(*task.points[in.low].result)) next.push_back(Interval{in.low, in.pending, 0, false, ""});
        if (e_mid != events_of(*task.points[in.high].result)) next.push_back(Interval{in.pending, in.high, 0, false, ""});
      }
      task.intervals = std::move(next);
    }
  }

  void finish_file(io::ResultFile& file, bool interrupted) {
    for (auto& task : tasks_) {
      bool cut = false;
      for (auto& in : task.intervals)
        if (in.status.empty()) {
          in.status = "interrupted";
          cut = true;
        }
      if (cut || task.stopped || (interrupted && task.order.empty())) task.status = "interrupted";
      else if (std::any_of(task.points.begin(), task.points.end(),
                           [](const Point& p) { return p.failed(); }))
        task.status = "failed";
    }
    std::vector<Task*> tasks;
    for (auto& t : tasks_) tasks.push_back(&t);
    file.design_tables.push_back(tasks_table(tasks, others_, total_, attributes()));
    file.design_tables.push_back(results_table());
    for (auto& task : tasks_)  // last: the tables name the cases
      for (auto& p : task.points)
        if (p.result) file.cases.push_back(std::move(*p.result));
  }

 private:
  void start(RefineTask& task) {
    if (std::any_of(task.points.begin(), task.points.end(), [](const Point& p) { return !p.result; })) {
      task.stopped = true;
      return;
    }
    for (std::size_t p = 0; p < task.points.size(); ++p) task.order.push_back(p);
    std::stable_sort(task.order.begin(), task.order.end(), [&](std::size_t a, std::size_t b) {
      return task.points[a].x < task.points[b].x;
    });
    if (task.order.size() < 2)  // e.g. the parameter swept in a zip with the other keys
      task.message = fmt::format("one value of {} in this combination: nothing to refine",
                                 spec_.parameter);
    const double span = task.points[task.order.back()].x - task.points[task.order.front()].x;
    task.tolerance = std::max(spec_.absolute_tolerance, spec_.tolerance * span);
    for (std::size_t k = 0; k + 1 < task.order.size(); ++k) {
      const Point& a = task.points[task.order[k]];
      const Point& b = task.points[task.order[k + 1]];
      if (a.failed() || b.failed() || !(a.x < b.x)) continue;  // a failed end: nothing to locate
      if (events_of(*a.result) != events_of(*b.result))
        task.intervals.push_back(Interval{task.order[k], task.order[k + 1], 0, false, ""});
    }
  }

  std::vector<std::pair<std::string, std::string>> attributes() const {
    return {{"kind", "refine"},
            {"parameter", spec_.parameter},
            {"tolerance", format_number(spec_.tolerance)},
            {"absolute_tolerance", format_number(spec_.absolute_tolerance)},
            {"max_evaluations", std::to_string(spec_.max_evaluations)}};
  }

  io::OutcomeTable results_table() const {
    using K = io::TableColumn::Kind;
    io::OutcomeTable t;
    t.name = "refine";
    task_columns(t.columns, others_);
    const std::size_t base = t.columns.size();
    for (const auto& [name, kind, units] : std::vector<std::tuple<const char*, K, const char*>>{
             {"status", K::Text, ""},           {"low", K::Number, "parameter"},
             {"high", K::Number, "parameter"},  {"width", K::Number, "parameter"},
             {"low_case_id", K::Text, ""},      {"high_case_id", K::Text, ""},
             {"low_events", K::Text, ""},       {"high_events", K::Text, ""},
             {"change", K::Text, ""}})
      t.columns.push_back({name, units, kind, {}, {}});
    for (const auto& task : tasks_) {
      std::vector<Interval> sorted = task.intervals;
      std::sort(sorted.begin(), sorted.end(), [&](const Interval& a, const Interval& b) {
        return task.points[a.low].x < task.points[b.low].x;
      });
      for (const auto& in : sorted) {
        put_task(t.columns, task);
        const Point& a = task.points[in.low];
        const Point& b = task.points[in.high];
        const auto ea = a.result ? events_of(*a.result) : std::vector<std::string>{};
        const auto eb = b.result ? events_of(*b.result) : std::vector<std::string>{};
        std::size_t k = base;
        t.columns[k++].texts.push_back(in.status);
        t.columns[k++].numbers.push_back(a.x);
        t.columns[k++].numbers.push_back(b.x);
        t.columns[k++].numbers.push_back(b.x - a.x);
        t.columns[k++].texts.push_back(a.result ? a.result->id : "");
        t.columns[k++].texts.push_back(b.result ? b.result->id : "");
        t.columns[k++].texts.push_back(fmt::format("{}", fmt::join(ea, " ")));
        t.columns[k++].texts.push_back(fmt::format("{}", fmt::join(eb, " ")));
        t.columns[k++].texts.push_back(change_between(ea, eb));
      }
    }
    t.attributes = attributes();
    numeric_parameters(t);
    return t;
  }

  const LoadedStudy& study_;
  const RefineSpec& spec_;
  std::vector<std::string> others_;
  std::string label_;
  std::vector<std::tuple<std::size_t, const StudyCase*, double>> base_;  // task, case, x
  std::map<int, std::size_t> number_to_slot_;
  std::vector<RefineTask> tasks_;
  std::size_t total_ = 0;
  bool based = false;
  std::vector<std::pair<std::size_t, std::size_t>> requests_;
};

// ------------------------------------------------------------------ the run

void check_output(const std::string& output) {
  if (output.empty()) return;
  std::error_code ec;
  const auto type = fs::status(output, ec).type();
  if (type == fs::file_type::directory)
    throw IoError(fmt::format("cannot write the result file '{}': it is a directory", output));
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw IoError(fmt::format("cannot write the result file '{}': {}", output, ec.message()));
}

template <class Driver>
RunReport run_rounds(Driver& driver, const LoadedStudy& study, const RunOptions& options,
                     InputCache& cache, const std::atomic<bool>& stop, const RunObserver& observer,
                     std::vector<std::string> swept_keys) {
  check_output(options.output);
  RunReport report;
  Evaluator evaluator(study, options, cache, stop, observer, report);
  bool interrupted = false;
  for (;;) {
    std::vector<StudyCase> cases = driver.propose();
    if (cases.empty()) break;
    const auto round = evaluator.prepare(std::move(cases));
    auto results = evaluator.run(round);
    report.cases += static_cast<int>(results.size());
    interrupted = interrupted || stop.load();
    driver.receive(std::move(results));
    if (stop.load()) {
      interrupted = true;
      break;
    }
  }
  io::ResultFile file;
  file.study_name = study.study.name;
  file.study_yaml = study.study.source_text;
  file.command_line = options.command_line;
  file.swept_keys = std::move(swept_keys);
  file.study_cases = 0;  // not known before the run: the design tables say what is complete
  file.study_key = options.study_key;
  driver.finish_file(file, interrupted);
  std::stable_sort(file.cases.begin(), file.cases.end(),
                   [](const io::ResultCase& a, const io::ResultCase& b) { return a.index < b.index; });
  file.complete = !interrupted;
  report.interrupted = interrupted;
  if (!options.output.empty()) {
    const fs::path out(options.output);
    if (out.has_parent_path()) {
      std::error_code ec;
      fs::create_directories(out.parent_path(), ec);
      if (ec || !fs::is_directory(out.parent_path()))
        throw IoError(fmt::format("cannot create the output folder '{}': {}",
                                  out.parent_path().string(),
                                  ec ? ec.message() : "a file of that name exists"));
    }
    io::write_result_file(options.output, file);
  }
  return report;
}

}  // namespace adaptive_impl

std::vector<PlannedCase> plan_adaptive(const LoadedStudy& study, const RunOptions& options,
                                       InputCache& cache) {
  using namespace adaptive_impl;
  const AdaptiveSpec& spec = *study.study.adaptive;
  RunReport report;
  std::atomic<bool> stop{false};
  RunObserver quiet;
  Evaluator evaluator(study, options, cache, stop, quiet, report);
  std::vector<StudyCase> cases;
  if (spec.search) {
    Search search(study, *spec.search, options);
    cases = search.propose();
  } else {
    Refine refine(study, *spec.refine, options);
    cases = refine.propose();
  }
  const auto round = evaluator.prepare(std::move(cases));
  std::vector<PlannedCase> plan = round.plan;
  for (std::size_t i = 0; i < plan.size(); ++i) plan[i].index = round.global_index[i];
  return plan;
}

RunReport run_adaptive(const LoadedStudy& study, const RunOptions& options, InputCache& cache,
                       const std::atomic<bool>& stop, const RunObserver& observer) {
  using namespace adaptive_impl;
  const AdaptiveSpec& spec = *study.study.adaptive;
  if (spec.search) {
    Search search(study, *spec.search, options);
    auto keys = study.study.swept_keys;
    keys.push_back(spec.search->parameter);
    return run_rounds(search, study, options, cache, stop, observer, keys);
  }
  Refine refine(study, *spec.refine, options);
  return run_rounds(refine, study, options, cache, stop, observer, study.study.swept_keys);
}

}  // namespace ccflutter::study
