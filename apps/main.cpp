// rgbdlab: simulation-and-evaluation harness for RGB-D SLAM. One binary, one subcommand per file.

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/commands.hpp"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*main)(const rgbdlab::apps::CommandArgs&);
};

constexpr Command kCommands[] = {
    {"simulate",
     "run a scenario and write a TUM dataset folder with truth",
     rgbdlab::apps::SimulateMain},
    {"ate", "absolute trajectory error, as TUM evaluate_ate.py", rgbdlab::apps::AteMain},
    {"rpe", "relative pose error, as TUM evaluate_rpe.py --fixed_delta", rgbdlab::apps::RpeMain},
    {"slam", "run a SLAM pipeline over a dataset folder", rgbdlab::apps::SlamMain},
    {"evaluate",
     "score a result folder against a dataset folder: metrics.json",
     rgbdlab::apps::EvaluateMain},
    {"run", "simulate + slam + evaluate in one process", rgbdlab::apps::RunMain},
    {"sweep", "run a parameter study: results.sqlite and results.csv", rgbdlab::apps::SweepMain},
    {"report",
     "write report.md with tables and plots for a sweep or a run",
     rgbdlab::apps::ReportMain},
};

void PrintUsage(std::FILE* out) {
  std::fprintf(out, "usage: rgbdlab COMMAND [ARGS...]   (rgbdlab COMMAND --help for details)\n\n");
  std::fprintf(out, "commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    PrintUsage(stdout);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.main(rgbdlab::apps::CommandArgs(argv + 2, argv + argc));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rgbdlab %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "rgbdlab: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return 2;
}
