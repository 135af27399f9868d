// rgbdlab sweep: runs a parameter study, one `rgbdlab run` process per point, into a sweep folder
// with results.sqlite and results.csv.

#include <csignal>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/config_io.hpp"
#include "evaluation/sweep/results_store.hpp"
#include "evaluation/sweep/sweep_runner.hpp"
#include "evaluation/sweep/sweep_spec.hpp"
#include "sim/scenario.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::apps {
namespace {

// most runs at a time: each is its own process with its own Embree scene and pipeline
constexpr int kMaxJobs = 1024;

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "sweep folder to write (required)"},
    {"-j", "--jobs", true, false, "runs at a time (default 1, at most 1024)"},
    {"--backend", "", true, false, "where runs execute: local (default; the only one for now)"},
    {"--resume", "", false, false, "skip the runs that already have a row in the sweep folder"},
    {"--retry-failed", "", false, false, "with --resume: run failed and timed-out runs again"},
    {"--dry-run", "", false, false, "check every point's configs and print the commands only"},
};

constexpr const char* kDescription =
    "Expands SWEEP.yaml (scenarios x pipelines x matrix x seeds; see\n"
    "evaluation/sweep/sweep_spec.hpp) and runs every point as its own `rgbdlab run` process\n"
    "(this binary), N at a time, each with the sweep's timeout_s. Writes SWEEP_DIR/runs/<id>/\n"
    "(the run folder and log.txt), results.sqlite (table runs: one row per finished run, failed\n"
    "and timed-out runs included) and results.csv (the same columns). Every point's scenario\n"
    "and pipeline are loaded with their overrides before anything runs, so a bad key stops the\n"
    "sweep at once. Ctrl-C stops the running processes; finished rows stay, and --resume does\n"
    "the rest. Exits 0 when every point has a row (failed runs are data, not errors).";

volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnSignal(int) {
  g_stop = 1;
}

// loads each distinct scenario and pipeline of the sweep with its overrides, so that a typo in a
// key is one error before any run and not a failed row in every run
void CheckConfigs(const std::vector<eval::SweepPoint>& points) {
  std::set<std::vector<std::string>> seen;
  for (const auto& p : points) {
    std::vector<std::string> scenario_key = {"s", p.scenario};
    scenario_key.insert(
        scenario_key.end(), p.scenario_overrides.begin(), p.scenario_overrides.end());
    std::vector<std::string> pipeline_key = {"p", p.pipeline};
    pipeline_key.insert(
        pipeline_key.end(), p.pipeline_overrides.begin(), p.pipeline_overrides.end());
    try {
      if (seen.insert(scenario_key).second) sim::LoadScenario(p.scenario, p.scenario_overrides);
      if (seen.insert(pipeline_key).second) {
        LoadYaml<slam::PipelineConfig>(p.pipeline, p.pipeline_overrides);
      }
    } catch (const std::exception& e) {
      throw std::invalid_argument("run " + p.run_id + ": " + e.what());
    }
  }
}

}  // namespace

int SweepMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab sweep SWEEP.yaml -o SWEEP_DIR [-j N] [--backend local] [--resume] "
      "[--retry-failed] [--dry-run]";
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o SWEEP_DIR is required (see --help)");
  const std::string backend = args->Get("--backend").value_or("local");
  if (backend != "local") {
    throw std::invalid_argument("--backend " + backend + ": unknown backend (available: local)");
  }
  const int jobs = args->GetCount("-j", 1, 1, kMaxJobs);
  if (args->Has("--retry-failed") && !args->Has("--resume")) {
    throw std::invalid_argument("--retry-failed needs --resume");
  }

  // the study, every point's configs checked before anything runs
  const eval::SweepSpec spec = eval::LoadSweepSpec(args->positionals[0]);
  const std::vector<eval::SweepPoint> points = eval::ExpandSweep(spec);
  CheckConfigs(points);
  if (args->Has("--dry-run")) {
    for (size_t i = 0; i < points.size(); ++i) {
      std::string line = points[i].run_id + ":";
      for (const auto& a : eval::PointCommandLine(points, i, "rgbdlab", *output)) line += " " + a;
      std::printf("%s\n", line.c_str());
    }
    std::printf("sweep: %zu runs (dry run, nothing written)\n", points.size());
    return 0;
  }

  // run, with Ctrl-C and SIGTERM stopping the runs cleanly
  eval::SweepOptions options;
  options.sweep_dir = *output;
  options.jobs = jobs;
  options.resume = args->Has("--resume");
  options.retry_failed = args->Has("--retry-failed");
  options.stop_requested = &g_stop;
  std::optional<Progress> progress;  // made at the first finished run, which knows the total
  options.on_progress = [&](const eval::SweepProgress& p) {
    if (!progress) progress.emplace("sweep " + spec.name + ": runs", p.total);
    if (p.last_status != eval::kStatusOk) {
      std::fprintf(stderr,
                   "sweep: %s: %s: %s\n",
                   p.last_run_id.c_str(),
                   p.last_status.c_str(),
                   p.last_message.c_str());
    }
    progress->Update(p.done);
  };
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const eval::SweepSummary summary = eval::RunSweep(spec, options);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (progress) progress->Finish();

  std::printf("sweep %s: %d runs: %d ok, %d failed, %d timed out, %d already done; %.1f s; %s\n",
              spec.name.c_str(),
              summary.points,
              summary.ok,
              summary.failed,
              summary.timeout,
              summary.skipped,
              summary.wall_s,
              (*output + "/results.sqlite").c_str());
  if (summary.interrupted) {
    std::fprintf(stderr, "sweep: interrupted; finish it with --resume\n");
    return 130;
  }
  return 0;
}

}  // namespace rgbdlab::apps
