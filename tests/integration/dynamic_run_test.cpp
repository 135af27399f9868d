// Paper 002 end to end through the real binary: `rgbdlab run` of the office walk with and
// without its people, with and without elimination, scored against the truth labels.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "core/io/file_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::RunRgbdlab;

constexpr int kFrames = 24;  // the first 0.8 s: the people walk across the view

// metrics.json of a run of `scenario` through `pipeline`
nlohmann::json RunMetrics(const std::string& name,
                          const std::string& scenario,
                          const std::string& pipeline) {
  const fs::path out = fs::temp_directory_path() / "rgbdlab_dynamic_run_test" /
                       (name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const CommandResult r =
      RunRgbdlab("run scenes/scenarios/" + scenario + ".yaml -c slam/configs/" + pipeline +
                 ".yaml -o " + out.string() + " --frames " + std::to_string(kFrames));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j =
      nlohmann::json::parse(io::ReadTextFile((out / "result" / "metrics.json").string()));
  if (pipeline.rfind("dyn_", 0) == 0) {
    EXPECT_TRUE(fs::exists(out / "result" / "dynamic.csv"));
  }
  fs::remove_all(out);
  return j;
}

TEST(DynamicRun, GhostPointsAreZeroForTheStaticOfficeAndPositiveWhenWalkersAreMapped) {
  const nlohmann::json empty =
      RunMetrics("static", "office_people_walk_static", "rgbd_slam_bionic");
  EXPECT_EQ(empty["map"]["ghost_points"], 0);
  EXPECT_TRUE(empty["dynamic"].is_null());
  const nlohmann::json people = RunMetrics("people", "office_people_walk", "rgbd_slam_bionic");
  EXPECT_GT(people["map"]["ghost_points"].get<int>(), 0);
}

TEST(DynamicRun, MaskingScoresItsDetectionsAndMapsFewerGhostsThanNoElimination) {
  const nlohmann::json plain = RunMetrics("plain", "office_people_walk", "rgbd_slam_bionic");
  const nlohmann::json masked = RunMetrics("hog", "office_people_walk", "dyn_hog_mask");
  const nlohmann::json& d = masked["dynamic"];
  ASSERT_TRUE(d.is_object()) << masked.dump();
  EXPECT_EQ(d["frames"], kFrames);
  EXPECT_EQ(d["frames_dropped"], 0);
  EXPECT_GT(d["truth_boxes"].get<int>(), 0);
  for (const char* key : {"precision",
                          "recall",
                          "map_50",
                          "frame_accuracy",
                          "static_pixels_masked_share",
                          "dynamic_pixels_mapped_share"}) {
    ASSERT_TRUE(d[key].is_number()) << key;
    EXPECT_GE(d[key].get<double>(), 0.0) << key;
    EXPECT_LE(d[key].get<double>(), 1.0) << key;
  }
  EXPECT_LT(d["dynamic_pixels_mapped_share"].get<double>(), 1.0);
  EXPECT_LT(masked["map"]["ghost_points"].get<int>(), plain["map"]["ghost_points"].get<int>());
}

TEST(DynamicRun, DroppingDropsTheFramesWithADetection) {
  const nlohmann::json dropped = RunMetrics("drop", "office_people_walk", "dyn_hog_drop");
  const nlohmann::json& d = dropped["dynamic"];
  ASSERT_TRUE(d.is_object());
  EXPECT_GT(d["frames_dropped"].get<int>(), 0);
  EXPECT_EQ(d["static_pixels_masked"], 0);
}

}  // namespace
}  // namespace rgbdlab
