// rgbdlab: simulation-and-evaluation harness for RGB-D SLAM. One binary, one subcommand per file.

#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <malloc.h>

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
    {"ate",
     "absolute trajectory error, as TUM evaluate_ate.py (or --preset evo)",
     rgbdlab::apps::AteMain},
    {"rpe",
     "relative pose error, as TUM evaluate_rpe.py --fixed_delta (or --preset evo)",
     rgbdlab::apps::RpeMain},
    {"slam", "run a SLAM pipeline over a dataset folder", rgbdlab::apps::SlamMain},
    {"evaluate",
     "score a result folder against a dataset folder: metrics.json",
     rgbdlab::apps::EvaluateMain},
    {"run", "simulate + slam + evaluate in one process", rgbdlab::apps::RunMain},
    {"sweep", "run a parameter study: results.sqlite and results.csv", rgbdlab::apps::SweepMain},
    {"report",
     "write report.md with tables and plots for a sweep or a run",
     rgbdlab::apps::ReportMain},
    {"render",
     "the map beside the true scene, in perspective, as a PNG",
     rgbdlab::apps::RenderMain},
    {"calibrate",
     "fit the modelled clock's unit costs on this machine",
     rgbdlab::apps::CalibrateMain},
    {"export",
     "write a dataset for another system: tum, orbslam2, rtabmap, fakenect",
     rgbdlab::apps::ExportMain},
    {"record", "record a Kinect v1 (libfreenect) into a dataset folder", rgbdlab::apps::RecordMain},
};

void PrintUsage(std::FILE* out) {
  std::fprintf(out, "usage: rgbdlab COMMAND [ARGS...]   (rgbdlab COMMAND --help for details)\n\n");
  std::fprintf(out, "commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

// Every frame allocates and frees images and clouds of a megabyte or more. glibc gives such blocks
// back to the kernel (mmap above 128 kB, heap trimming above twice that), and the next frame's
// block faults its pages in again, which this VM makes slow: 14 % of `rgbdlab evaluate`'s CPU
// time. Freed memory is kept for reuse instead; the process never holds more than its peak.
void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks below 256 MB from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // its free top kept up to 1 GB
#endif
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
  KeepFreedMemory();
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.main(rgbdlab::apps::CommandArgs(argv + 2, argv + argc));
    } catch (const std::bad_alloc&) {
      // the inputs' sizes are checked against documented limits first (docs/bad_input.md), so
      // this is a machine with less memory than the input needs
      std::fprintf(stderr,
                   "rgbdlab %s: error: out of memory: the input needs more memory than this "
                   "machine has (limits: docs/bad_input.md)\n",
                   c.name);
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rgbdlab %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "rgbdlab: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return 2;
}
