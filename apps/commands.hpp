#pragma once

/// The subcommands of `rgbdlab`, one file each. Each takes its arguments without the program and
/// subcommand names and returns the process exit code; errors propagate as exceptions to main().

#include <string>
#include <vector>

namespace rgbdlab::apps {

using CommandArgs = std::vector<std::string>;

int SimulateMain(const CommandArgs& args);
int AteMain(const CommandArgs& args);
int RpeMain(const CommandArgs& args);
int SlamMain(const CommandArgs& args);
int EvaluateMain(const CommandArgs& args);
int RunMain(const CommandArgs& args);
int SweepMain(const CommandArgs& args);
int ReportMain(const CommandArgs& args);
int RenderMain(const CommandArgs& args);
int CalibrateMain(const CommandArgs& args);
int ExportMain(const CommandArgs& args);
int RecordMain(const CommandArgs& args);

}  // namespace rgbdlab::apps
