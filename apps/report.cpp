// rgbdlab report: turns a sweep folder or a run folder into REPORT_DIR/report.md with tables and
// PNG plots, through reports/make_report.py (Python 3 + matplotlib).

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/output_folder.hpp"
#include "evaluation/run/result_folder.hpp"

namespace rgbdlab::apps {
namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "report folder to write (required)"},
    {"--python",
     "",
     true,
     false,
     "Python 3 with numpy and matplotlib (default: $RGBDLAB_PYTHON, else /usr/bin/python3 where "
     "it exists, the Debian one with python3-matplotlib, else python3 from PATH)"},
};

constexpr const char* kDescription =
    "Reads SWEEP_DIR/results.sqlite (or a run folder's result/metrics.json) and writes\n"
    "REPORT_DIR/report.md: a metrics table, metric-versus-parameter plots for each swept\n"
    "numeric key, per-frame registration times, top-view trajectories and a few sentences on\n"
    "what the numbers show. The generator is reports/make_report.py, found as the first of:\n"
    "$RGBDLAB_REPORT_SCRIPT; reports/make_report.py in the source tree this binary was built\n"
    "from; reports/make_report.py under the current folder.";

std::string FindScript() {
  if (const char* env = std::getenv("RGBDLAB_REPORT_SCRIPT"); env != nullptr && *env != '\0') {
    if (!fs::exists(env)) {
      throw std::runtime_error(std::string("RGBDLAB_REPORT_SCRIPT=") + env + ": no such file");
    }
    return env;
  }
  std::vector<fs::path> candidates;
#ifdef RGBDLAB_SOURCE_DIR
  candidates.push_back(fs::path(RGBDLAB_SOURCE_DIR) / "reports" / "make_report.py");
#endif
  candidates.push_back(fs::path("reports") / "make_report.py");
  for (const auto& c : candidates) {
    if (fs::exists(c)) return c.string();
  }
  throw std::runtime_error(
      "cannot find reports/make_report.py (set RGBDLAB_REPORT_SCRIPT to its path)");
}

std::string DefaultPython() {
  if (const char* env = std::getenv("RGBDLAB_PYTHON"); env != nullptr && *env != '\0') return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace

int ReportMain(const CommandArgs& argv) {
  const std::string synopsis = "rgbdlab report SWEEP_DIR|RUN -o REPORT_DIR [--python PYTHON]";
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o REPORT_DIR is required (see --help)");
  const std::string input = args->positionals[0];
  if (!fs::is_directory(input)) throw std::invalid_argument(input + ": not a folder");
  const std::string python = args->Get("--python").value_or(DefaultPython());
  const std::string script = FindScript();
  io::CheckOutputFolder(*output, io::OutputKind::kReport, {input});

  // the generator writes a fresh staging folder (no earlier report's PNGs), swapped in on success;
  // it runs as a child with our stdout and stderr, and prints its own one-line errors
  eval::StagedFolder staged(*output, io::OutputKind::kReport);
  std::vector<std::string> command = {
      python,
      script,
      input,
      "-o",
      staged.staging_path(),
      "--final-output",
      *output,
      // the report draws its perspective map pictures with this binary's `render`
      "--rgbdlab",
      fs::read_symlink("/proc/self/exe").string()};
  std::vector<char*> c_argv;
  for (auto& a : command) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::execvp(c_argv[0], c_argv.data());
    std::fprintf(stderr, "rgbdlab report: cannot execute %s\n", c_argv[0]);
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 1) return 1;  // the script said why
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(script + " failed (" +
                             (WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                                : std::string("killed by a signal")) +
                             ")");
  }
  staged.Commit();
  return 0;
}

}  // namespace rgbdlab::apps
