// End-to-end tests of what rgbdlab answers to bad input (docs/bad_input.md): the real binary, one
// class of bad input per test, each checking the exit code, the one-line message and that nothing
// the user had was replaced.

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/io/file_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;
using test::RunRgbdlab;
using testing::HasSubstr;
using testing::Not;

const fs::path kRoot = fs::temp_directory_path() / "rgbdlab_bad_input_test";

fs::path TempDir(const std::string& name) {
  const fs::path dir = kRoot / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// one line on the output: the command's own error line and nothing else
int Lines(const std::string& output) {
  int lines = 0;
  for (const char c : output) lines += c == '\n' ? 1 : 0;
  return lines;
}

// a two-frame dataset and its result, made once for the suite
class BadInput : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // one folder per process: ctest may run this suite's tests side by side
    const fs::path dir = TempDir("shared" + std::to_string(::getpid()));
    dataset_ = dir / "pair";
    result_ = dir / "result";
    const CommandResult sim =
        RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " + dataset_.string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const CommandResult slam = RunRgbdlab(
        "slam " + dataset_.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " + result_.string());
    ASSERT_EQ(slam.exit_code, 0) << slam.output;
    const CommandResult evaluate =
        RunRgbdlab("evaluate " + dataset_.string() + " " + result_.string());
    ASSERT_EQ(evaluate.exit_code, 0) << evaluate.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dataset_.parent_path()); }
  static fs::path dataset_;
  static fs::path result_;
};
fs::path BadInput::dataset_;
fs::path BadInput::result_;

// ---- destructive outputs: -o is a new path or a folder of this kind that rgbdlab wrote

TEST_F(BadInput, SimulateRefusesAFileAsOutput) {
  const fs::path file = TempDir("file") / "afile.txt";
  WriteText(file, "my notes\n");
  const CommandResult r =
      RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " + file.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(file.string() + ": exists and is not a folder"));
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_EQ(io::ReadTextFile(file.string()), "my notes\n");
}

TEST_F(BadInput, SimulateRefusesAFolderItDidNotWrite) {
  const fs::path folder = TempDir("notes") / "folder_with_notes";
  fs::create_directories(folder);
  WriteText(folder / "notes.txt", "keep me\n");
  const CommandResult r =
      RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " + folder.string() + "/");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("is a folder that rgbdlab did not write"));
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_EQ(io::ReadTextFile((folder / "notes.txt").string()), "keep me\n");
}

TEST_F(BadInput, SlamRefusesToWriteOverOrInsideItsInputDataset) {
  const std::string before = io::ReadTextFile((dataset_ / "depth.txt").string());
  for (const fs::path& output : {dataset_, dataset_ / "result"}) {
    const CommandResult r = RunRgbdlab("slam " + dataset_.string() +
                                       " -c slam/configs/rgbd_icp_raw.yaml -o " + output.string());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.output, HasSubstr("lies inside the input " + dataset_.string()));
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
  EXPECT_EQ(io::ReadTextFile((dataset_ / "depth.txt").string()), before);
  EXPECT_FALSE(fs::exists(dataset_ / "result"));
}

TEST_F(BadInput, SlamRefusesADatasetAsItsResultFolder) {
  const fs::path other = TempDir("other_dataset") / "pair";
  fs::copy(dataset_, other, fs::copy_options::recursive);
  const CommandResult r = RunRgbdlab("slam " + dataset_.string() +
                                     " -c slam/configs/rgbd_icp_raw.yaml -o " + other.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("holds a dataset folder of rgbdlab"));
  EXPECT_TRUE(fs::exists(other / "depth.txt"));
}

TEST_F(BadInput, OwnOutputsAreReplacedWithOrWithoutTheMarker) {
  const fs::path out = TempDir("replace") / "result";
  const std::string slam =
      "slam " + dataset_.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " + out.string();
  ASSERT_EQ(RunRgbdlab(slam).exit_code, 0);
  EXPECT_EQ(io::ReadTextFile((out / ".rgbdlab").string()).substr(0, 15), "rgbdlab result\n");
  // a result folder of an older rgbdlab, without the marker, is recognised by its files
  fs::remove(out / ".rgbdlab");
  const CommandResult again = RunRgbdlab(slam);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::exists(out / ".rgbdlab"));
}

TEST_F(BadInput, StagingLeftByAKilledRunIsRemovedByTheNextRun) {
  const fs::path dir = TempDir("killed");
  // process 999999999 does not run: its staging folder and its moved-aside dataset are stale
  fs::create_directories(dir / "pair.partial999999999" / "depth");
  fs::copy(dataset_, dir / "pair.old999999998", fs::copy_options::recursive);
  const CommandResult r =
      RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " + (dir / "pair").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "pair.partial999999999"));
  EXPECT_FALSE(fs::exists(dir / "pair.old999999998"));
  EXPECT_TRUE(fs::exists(dir / "pair" / "depth.txt"));
}

// ---- partial writes: evaluate writes metrics.json and map_error.ply, or neither

TEST_F(BadInput, EvaluateWritesNothingWhenMapErrorPlyCannotBeWritten) {
  const fs::path result = TempDir("evaluate") / "result";
  fs::copy(result_, result, fs::copy_options::recursive);
  fs::remove(result / "metrics.json");
  fs::remove(result / "map_error.ply");
  fs::create_directories(result / "map_error.ply");
  const CommandResult r = RunRgbdlab("evaluate " + dataset_.string() + " " + result.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("map_error.ply: is a folder, expected a file"));
  EXPECT_FALSE(fs::exists(result / "metrics.json"));
  // and with -o elsewhere: the metrics file does not appear either
  const fs::path metrics = result.parent_path() / "m.json";
  EXPECT_EQ(RunRgbdlab("evaluate " + dataset_.string() + " " + result.string() + " -o " +
                       metrics.string())
                .exit_code,
            1);
  EXPECT_FALSE(fs::exists(metrics));
}

TEST_F(BadInput, EvaluateRefusesAMetricsOutputThatIsNotOneItWrote) {
  const fs::path dir = TempDir("evaluate_output");
  WriteText(dir / "notes.json", "my notes\n");
  const CommandResult r = RunRgbdlab("evaluate " + dataset_.string() + " " + result_.string() +
                                     " -o " + (dir / "notes.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("is not a metrics.json that evaluate wrote"));
  EXPECT_EQ(io::ReadTextFile((dir / "notes.json").string()), "my notes\n");
  const CommandResult inside = RunRgbdlab("evaluate " + dataset_.string() + " " + result_.string() +
                                          " -o " + (dataset_ / "metrics.json").string());
  EXPECT_EQ(inside.exit_code, 1);
  EXPECT_THAT(inside.output, HasSubstr("lies inside the input dataset"));
}

// ---- silent wrong results become errors or warnings

TEST_F(BadInput, AnEmptyMapIsAnError) {
  const fs::path dir = TempDir("empty_map");
  const CommandResult r =
      RunRgbdlab("slam " + dataset_.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " +
                 (dir / "result").string() +
                 " --set rgbd_icp.stadia.min_m=100 --set rgbd_icp.stadia.max_m=101");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("map.ply: the map is empty"));
}

TEST_F(BadInput, MissingRgbTxtAndCalibrationAreWarnings) {
  const fs::path copy = TempDir("tum_like") / "pair";
  fs::copy(dataset_, copy, fs::copy_options::recursive);
  fs::remove(copy / "rgb.txt");
  fs::remove(copy / "calibration.yaml");
  const CommandResult r =
      RunRgbdlab("slam " + copy.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " +
                 (copy.parent_path() / "result").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: " + (copy / "rgb.txt").string() + ": no such file"));
  EXPECT_THAT(r.output,
              HasSubstr("calibration.yaml: no such file; using TUM RGB-D's default calibration"));
}

TEST_F(BadInput, NegativeAndFractionalCountsAreErrors) {
  const fs::path dir = TempDir("counts");
  const std::string gt = (dataset_ / "groundtruth.txt").string();
  const std::string est = (result_ / "trajectory.txt").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"simulate scenes/scenarios/lab_desk_pair.yaml -o " + (dir / "p").string() +
           " --preview-frames -1",
       "--preview-frames -1: expected a whole number from 0 to 1000"},
      {"rpe " + gt + " " + est + " --delta 1.5 --delta-unit f",
       "--delta 1.5: with --delta-unit f expected a whole number of frames"},
      {"sweep x.yaml -o " + (dir / "s").string() + " -j 100000000000",
       "-j 100000000000: expected a whole number from 1 to 1024"},
  };
  for (const auto& c : cases) {
    const CommandResult r = RunRgbdlab(c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
}

// ---- valid input: the timestamps the TUM scripts read

TEST_F(BadInput, AteReadsExponentAndLongDecimalStamps) {
  const fs::path dir = TempDir("stamps");
  // numpy's %.18e for the ground truth, Python's repr (17 significant digits) for the estimate
  const std::string gt_text = io::ReadTextFile((dataset_ / "groundtruth.txt").string());
  std::string exp_text;
  for (size_t start = 0; start < gt_text.size();) {
    const size_t end = gt_text.find('\n', start);
    const std::string line = gt_text.substr(start, end - start);
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.find(' ');
    char stamp[64];
    std::snprintf(stamp, sizeof(stamp), "%.18e", std::stod(line.substr(0, space)));
    exp_text += stamp + line.substr(space) + "\n";
  }
  WriteText(dir / "gt.txt", exp_text);
  const CommandResult r =
      RunRgbdlab("ate " + (dir / "gt.txt").string() + " " + (result_ / "trajectory.txt").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("compared_pose_pairs 2 pairs"));
}

// ---- unclear messages become one line naming the file, key or argument

TEST_F(BadInput, MessagesNameTheFileKeyOrArgument) {
  const fs::path dir = TempDir("messages");
  const std::string gt = (dataset_ / "groundtruth.txt").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"ate " + dataset_.string() + " " + gt, dataset_.string() + ": is a folder, expected a file"},
      {"rpe " + gt + " " + gt + " --delta-unit km", "--delta-unit km: expected s (seconds), f"},
      {"slam " + dataset_.string() + " -c slam/configs -o " + (dir / "r").string(),
       "slam/configs: is a folder, expected a file"},
      {"simulate scenes/scenarios/lab_desk_pair.yaml -o " + (dir / "big").string() +
           " --set sensor.ir_intrinsics.width=100000 --set sensor.ir_intrinsics.height=100000",
       "ir_intrinsics: CameraIntrinsics::width x height 100000x100000 is more than the limit"},
      {"evaluate " + dataset_.string() + " " + result_.string() + " -o " +
           (dir / "m.json").string() + " --spacing 1e-7",
       "sample_spacing_m (--spacing) 1e-07 m would sample"},
  };
  for (const auto& c : cases) {
    const CommandResult r = RunRgbdlab(c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "m.json"));
}

TEST_F(BadInput, APreviewOfATinySensorIsWritten) {
  const fs::path out = TempDir("tiny_sensor") / "pair";
  const std::string one_pixel = "'{width: 1, height: 1, fx: 1, fy: 1, cx: 0, cy: 0}'";
  const CommandResult r = RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " +
                                     out.string() + " --set sensor.ir_intrinsics=" + one_pixel +
                                     " --set sensor.rgb_intrinsics=" + one_pixel);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "preview.png"));
}

TEST_F(BadInput, ReportPrintsNoTracebackAndLeavesNoOldFiles) {
  const fs::path dir = TempDir("report");
  fs::create_directories(dir / "run" / "result");
  WriteText(dir / "run" / "result" / "metrics.json", "{\"ate\": ");
  const CommandResult run =
      RunRgbdlab("report " + (dir / "run").string() + " -o " + (dir / "r1").string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.output, HasSubstr("metrics.json: not valid JSON"));
  EXPECT_THAT(run.output, Not(HasSubstr("Traceback")));
  EXPECT_EQ(Lines(run.output), 1) << run.output;
  fs::create_directories(dir / "sweep");
  WriteText(dir / "sweep" / "results.sqlite", "not a database\n");
  const CommandResult sweep =
      RunRgbdlab("report " + (dir / "sweep").string() + " -o " + (dir / "r2").string());
  EXPECT_EQ(sweep.exit_code, 1);
  EXPECT_THAT(sweep.output, HasSubstr("results.sqlite: cannot read the sweep's results"));
  EXPECT_THAT(sweep.output, Not(HasSubstr("Traceback")));
  EXPECT_FALSE(fs::exists(dir / "r1"));
  // a reused report folder is replaced whole: no PNG of an earlier report stays
  const fs::path report = dir / "r3";
  ASSERT_EQ(RunRgbdlab("report " + result_.string() + " -o " + report.string()).exit_code, 0);
  WriteText(report / "param_old.png", "");
  const CommandResult again = RunRgbdlab("report " + result_.string() + " -o " + report.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::exists(report / "report.md"));
  EXPECT_FALSE(fs::exists(report / "param_old.png"));
}

}  // namespace
}  // namespace rgbdlab
