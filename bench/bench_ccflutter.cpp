// Benchmarks of the per-airspeed pipeline and of whole studies (make bench). Medians over
// repetitions; per-airspeed figures are reported as the counter us_per_airspeed.
#include <benchmark/benchmark.h>

#include <atomic>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "ccflutter/io/result_file.hpp"
#include "ccflutter/stability/analysis.hpp"
#include "ccflutter/stability/crossings.hpp"
#include "ccflutter/stability/root_locus.hpp"
#include "ccflutter/study/loader.hpp"
#include "ccflutter/study/runner.hpp"

using namespace ccflutter;

namespace {

const std::string kSource = CCFLUTTER_SOURCE_DIR;

/// The baseline aircraft with high blowing (MODEL.md §6) at N elements, airspeeds 60-1000 ft/s.
stability::CaseDefinition baseline(int elements, int airspeeds, stability::SolverKind solver) {
  static study::InputCache cache;  // the airfoil table is parsed once
  study::Value tree = study::load_yaml_file(kSource + "/configs/baseline.yaml");
  study::apply_set(tree, "wing.blowing={schedule: constant_pressure_ratio, cmu_mach2: 0.004}");
  study::apply_set(tree, "wing.elements=" + std::to_string(elements));
  study::apply_set(tree, "flight.velocity={start: 60, stop: 1000, num: " + std::to_string(airspeeds) + "}");
  auto c = study::parse_case_config(tree, cache).definition;
  c.solver = solver;
  return c;
}

struct Prepared {
  stability::CaseDefinition definition;
  std::shared_ptr<const stability::StructuralCase> structure;
  std::unique_ptr<stability::AeroelasticModel> model;
};

Prepared prepare(int elements, int airspeeds, stability::SolverKind solver) {
  Prepared p;
  p.definition = baseline(elements, airspeeds, solver);
  p.structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(p.definition));
  p.model = std::make_unique<stability::AeroelasticModel>(p.definition, p.structure);
  return p;
}

void BM_StateMatrixAssembly(benchmark::State& state) {
  const auto p = prepare(static_cast<int>(state.range(0)), 2, stability::SolverKind::Reduced);
  for (auto _ : state) benchmark::DoNotOptimize(p.model->modal_system(300.0));
}

void BM_EigenSolve(benchmark::State& state) {
  const auto solver = state.range(1) ? stability::SolverKind::Full : stability::SolverKind::Reduced;
  const auto p = prepare(static_cast<int>(state.range(0)), 2, solver);
  const auto system = p.model->modal_system(300.0);
  const auto neutral = stability::neutral_subspace(*p.model);
  for (auto _ : state) benchmark::DoNotOptimize(stability::solve_roots(system, 300.0, neutral));
  state.SetLabel(solver == stability::SolverKind::Full ? "full" : "reduced");
}

void BM_Tracking(benchmark::State& state) {
  // One assignment step of the eigen path (Hungarian on MAC and eigenvalue distance).
  const auto p = prepare(20, 2, stability::SolverKind::Reduced);
  const stability::RootLocus locus(*p.model, {300.0, 301.0});
  const auto roots = locus.roots(302.0);
  const stability::ModeTracker tracker(p.definition.tracking, 19.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(tracker.match(roots, 302.0, locus.states()[1], &locus.states()[0]));
}

void BM_NewtonRoot(benchmark::State& state) {
  // One tracked root continued on the rational form T(p) z = 0 (the fast path, per mode).
  const auto p = prepare(20, 2, stability::SolverKind::Reduced);
  const stability::RootLocus locus(*p.model, {300.0, 301.0});
  const auto form = locus.form(302.0);
  const auto& root = locus.states()[1].roots[1];
  for (auto _ : state) benchmark::DoNotOptimize(stability::newton_root(form, root.p, root.z));
}

void BM_RationalForm(benchmark::State& state) {
  // The n x n rational form T(p; V) at one airspeed (modal system, residues, deflation).
  const auto p = prepare(20, 2, stability::SolverKind::Reduced);
  const stability::AirspeedFamily family(*p.model);
  for (auto _ : state) benchmark::DoNotOptimize(family.form(302.0));
}

void BM_PerAirspeed(benchmark::State& state) {
  // The tracked root locus alone (no crossings), 2000 airspeeds.
  const auto p = prepare(static_cast<int>(state.range(0)), 2000, stability::SolverKind::Reduced);
  for (auto _ : state) benchmark::DoNotOptimize(stability::RootLocus(*p.model, p.definition.flight.velocities));
  state.counters["us_per_airspeed"] = benchmark::Counter(
      2000.0 * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

void BM_WholeCase(benchmark::State& state) {
  // analyse_case over 2000 airspeeds: structure, root locus, crossings, damping minima.
  const auto c = baseline(static_cast<int>(state.range(0)), 2000, stability::SolverKind::Reduced);
  for (auto _ : state) benchmark::DoNotOptimize(stability::analyse_case(c));
  state.counters["us_per_airspeed"] = benchmark::Counter(
      2000.0 * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

void BM_CaseSensitivities(benchmark::State& state) {
  // One case of the baseline aircraft with high blowing as configs/baseline.yaml has it (20
  // elements, 95 airspeeds), config parse included, without (0) and with the 6 sensitivities of
  // issue 16 (EI, GJ, pitch inertia, root offset, sweep, cmu_mach2): acceptance <= 1.5x.
  study::InputCache cache;
  study::Value tree = study::load_yaml_file(kSource + "/configs/baseline.yaml");
  study::apply_set(tree, "wing.blowing={schedule: constant_pressure_ratio, cmu_mach2: 0.004}");
  if (state.range(0) > 0)
    study::apply_set(tree, "analysis.sensitivities=[wing.EI, wing.GJ, fuselage.pitch_inertia, "
                           "wing.root_offset, wing.sweep, wing.blowing.cmu_mach2]");
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto r = stability::analyse_case(study::parse_case_config(tree, cache).definition);
    rows = r.sensitivities.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["sensitivity_rows"] = static_cast<double>(rows);
}

void BM_Case95(benchmark::State& state) {
  // The issue-14 case: baseline aircraft, high blowing, 95 airspeeds 60-1000 ft/s, 20 elements,
  // every event refined (analyse_case: structure, modes, root locus, crossings, minima).
  const auto c = baseline(20, 95, stability::SolverKind::Reduced);
  for (auto _ : state) benchmark::DoNotOptimize(stability::analyse_case(c));
}

/// [ms] CPU time of this thread (the stage figures: other processes on the machine do not count).
double thread_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

void BM_CaseStages(benchmark::State& state) {
  // What each stage of the issue-14 case costs (thread CPU ms per case, counters): structure and
  // modes; the start at the first airspeed (density continuation, first knot, the one eigen solve
  // there); the airspeed continuation (knots); the roots at the output airspeeds; event
  // refinement (crossings, minima, splits); writing the one-case result file. The counts of the
  // eigen path (eigen solves, steps the continuation could not take by Newton, points still
  // ambiguous at the minimum step) are per case.
  const int airspeeds = static_cast<int>(state.range(0));
  const auto c = baseline(20, airspeeds, stability::SolverKind::Reduced);
  const auto& v = c.flight.velocities;
  const auto file = std::filesystem::temp_directory_path() / "ccflutter_bench_stages.h5";
  double t_structure = 0, t_start = 0, t_continuation = 0, t_outputs = 0, t_events = 0, t_write = 0;
  double eigen_solves = 0, eigen_steps = 0, ambiguous = 0, knots = 0;
  for (auto _ : state) {
    double t0 = thread_ms();
    auto structure = std::make_shared<const stability::StructuralCase>(stability::build_structure(c));
    const stability::AeroelasticModel model(c, structure);
    double t1 = thread_ms();
    t_structure += t1 - t0;
    { const stability::RootLocus start(model, {v.front()}); benchmark::DoNotOptimize(start.knots()); }
    double t2 = thread_ms();
    t_start += t2 - t1;
    { const stability::RootLocus ends(model, {v.front(), v.back()}); benchmark::DoNotOptimize(ends.knots()); }
    double t3 = thread_ms();
    t_continuation += (t3 - t2) - (t2 - t1);
    const stability::RootLocus locus(model, v);
    double t4 = thread_ms();
    t_outputs += (t4 - t3) - (t3 - t2);
    const auto events = stability::find_events(locus, c.structural_damping, c.flight.speed_of_sound);
    benchmark::DoNotOptimize(events.crossings);
    double t5 = thread_ms();
    t_events += t5 - t4;
    state.PauseTiming();
    const auto result = stability::analyse_case(c, structure);  // the result the runner writes
    state.ResumeTiming();
    double t6 = thread_ms();
    io::ResultFile out;
    out.study_name = "bench_stages";
    io::ResultCase rc;
    rc.id = "case";
    rc.key = "bench";
    rc.result = result;
    out.cases.push_back(std::move(rc));
    io::write_result_file(file.string(), out);
    t_write += thread_ms() - t6;
    const auto counts = locus.counts();
    eigen_solves += counts.eigen_solves;
    eigen_steps += counts.eigen_steps;
    knots += static_cast<double>(locus.knots().size());
    for (const auto& s : locus.states())
      for (int f : s.flagged) ambiguous += f;
  }
  const auto per_case = [&](double x) { return benchmark::Counter(x, benchmark::Counter::kAvgIterations); };
  state.counters["ms_structure"] = per_case(t_structure);
  state.counters["ms_start"] = per_case(t_start);
  state.counters["ms_continuation"] = per_case(t_continuation);
  state.counters["ms_outputs"] = per_case(t_outputs);
  state.counters["ms_events"] = per_case(t_events);
  state.counters["ms_write"] = per_case(t_write);
  state.counters["knots"] = per_case(knots);
  state.counters["eigen_solves"] = per_case(eigen_solves);
  state.counters["eigen_steps"] = per_case(eigen_steps);
  state.counters["ambiguous"] = per_case(ambiguous);
  std::filesystem::remove(file);
}

double run_study_seconds(const std::string& path, int threads) {
  study::InputCache cache;
  const auto loaded = study::load_and_validate(path, {}, cache);
  study::RunOptions o;
  o.threads = threads;
  o.cache_dir = "";
  const auto plan = study::plan_study(loaded, o, cache);
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  study::run_study(loaded, plan, o, stop, study::RunObserver{});
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_PaperStudies(benchmark::State& state) {
  // Every study in studies/ (the make paper set) with -j threads, no cache, no output.
  const int threads = static_cast<int>(state.range(0));
  std::vector<std::string> studies;
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/studies"))
    if (e.path().extension() == ".yaml") studies.push_back(e.path().string());
  std::sort(studies.begin(), studies.end());
  for (auto _ : state) {
    double total = 0;
    for (const auto& s : studies) total += run_study_seconds(s, threads);
    state.SetIterationTime(total);
  }
  state.SetLabel("-j " + std::to_string(threads));
}

void BM_Study100x200(benchmark::State& state) {
  // A 100-case, 200-airspeed study (10 sweeps x 10 fuselage inertias) with -j 1 and -j 2.
  const auto path = std::filesystem::temp_directory_path() / "ccflutter_bench_100x200.yaml";
  std::ofstream(path) << "study: bench_100x200\nbase: " << kSource << "/configs/baseline.yaml\n"
                      << "set:\n  wing.blowing: {schedule: constant_pressure_ratio, cmu_mach2: 0.004}\n"
                      << "  flight.velocity: {start: 80, stop: 1000, num: 200}\n"
                      << "sweep:\n  product:\n    wing.sweep: {start: -45, stop: 45, num: 10}\n"
                      << "    fuselage.pitch_inertia: {start: 8559, stop: 34237, num: 10}\n";
  for (auto _ : state) state.SetIterationTime(run_study_seconds(path.string(), static_cast<int>(state.range(0))));
  state.SetLabel("-j " + std::to_string(state.range(0)));
}

/// Seconds (wall and CPU of the process) of computing `path` into `cache` (and `out`), then of a
/// fully cached rerun: the robustness issue's "cost out of proportion" (a cached rerun of 2000
/// small cases cost as much as computing them). Through the runner as the CLI calls it, result
/// file, manifest and stored study result (study/result_store.hpp) included.
struct ComputeThenCached {
  double compute = 0, cached = 0, compute_cpu = 0, cached_cpu = 0;
};

ComputeThenCached compute_then_cached(const std::string& path, const std::string& cache_dir,
                                      const std::string& out, int threads) {
  const auto timed = [&] {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    study::InputCache cache;
    const auto loaded = study::load_and_validate(path, {}, cache);
    study::RunOptions o;
    o.threads = threads;
    o.cache_dir = cache_dir;
    o.output = out;
    const auto plan = study::plan_study(loaded, o, cache, &o.study_key);
    std::atomic<bool> stop{false};
    study::run_study(loaded, plan, o, stop, study::RunObserver{});
    return std::pair{std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                     static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC};
  };
  std::filesystem::remove_all(cache_dir);
  ComputeThenCached t;
  std::tie(t.compute, t.compute_cpu) = timed();
  std::tie(t.cached, t.cached_cpu) = timed();
  return t;
}

void report_cached(benchmark::State& state, const ComputeThenCached& t) {
  state.SetIterationTime(t.cached);
  state.counters["compute_s"] = t.compute;
  state.counters["cached_over_compute"] = t.cached / t.compute;
  state.counters["cpu_cached_over_compute"] = t.cached_cpu / t.compute_cpu;
}

void BM_CachedRerun(benchmark::State& state) {
  // 2000 small cases (8 elements, 12 airspeeds; 40 sweeps x 50 pitch inertias) with -j 2:
  // computed, then rerun from the cache. Manual time: the cached rerun; counters: its ratios.
  const auto dir = std::filesystem::temp_directory_path() / "ccflutter_bench_cached";
  std::filesystem::create_directories(dir);
  const auto path = dir / "small2000.yaml";
  std::ofstream(path) << "study: small2000\nbase: " << kSource << "/configs/baseline.yaml\n"
                      << "set: {wing.elements: 8, flight.velocity: {start: 100, stop: 600, num: 12}}\n"
                      << "sweep:\n  product:\n    wing.sweep: {start: -20, stop: 20, num: 40}\n"
                      << "    fuselage.pitch_inertia: {start: 20000, stop: 40000, num: 50}\n";
  for (auto _ : state)
    report_cached(state, compute_then_cached(path.string(), (dir / "cache").string(),
                                             (dir / "out.h5").string(), 2));
  std::filesystem::remove_all(dir);
}

void BM_CachedRerunSections(benchmark::State& state) {
  // The measurement: the 2000 typical sections of tests/data/robust/many_sections.yaml
  // (a few ms each, 34 HDF5 objects per case in the result file), -j 2.
  const auto dir = std::filesystem::temp_directory_path() / "ccflutter_bench_cached_sections";
  std::filesystem::create_directories(dir);
  for (auto _ : state)
    report_cached(state, compute_then_cached(std::string(kSource) + "/tests/data/robust/many_sections.yaml",
                                             (dir / "cache").string(), (dir / "out.h5").string(), 2));
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_StateMatrixAssembly)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Arg(320)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EigenSolve)->Args({20, 0})->Args({320, 0})->Args({10, 1})->Args({20, 1})->Args({40, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Tracking)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NewtonRoot)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RationalForm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PerAirspeed)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_WholeCase)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Arg(320)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CaseSensitivities)->Arg(0)->Arg(6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Case95)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CaseStages)->Arg(95)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperStudies)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Study100x200)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CachedRerun)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CachedRerunSections)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
