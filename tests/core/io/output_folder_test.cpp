// The output rule (core/io/output_folder.hpp) and all-or-nothing file replacement (file_io.hpp).

#include "core/io/output_folder.hpp"

#include <filesystem>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::ThrowsMessage;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_output_folder_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CheckOutputFolder, TakesNewPathsEmptyFoldersAndItsOwnKind) {
  const fs::path dir = TempDir("own");
  EXPECT_NO_THROW(CheckOutputFolder((dir / "new").string(), OutputKind::kResult));
  EXPECT_NO_THROW(CheckOutputFolder(dir.string(), OutputKind::kResult));  // empty
  WriteOutputMarker(dir.string(), OutputKind::kResult);
  WriteFileAtomic((dir / "extra.txt").string(), "x");
  EXPECT_NO_THROW(CheckOutputFolder(dir.string(), OutputKind::kResult));
  EXPECT_THAT([&] { CheckOutputFolder(dir.string(), OutputKind::kDataset); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("holds a result folder")));
}

TEST(CheckOutputFolder, RecognisesFoldersWrittenBeforeTheMarker) {
  const fs::path dir = TempDir("legacy");
  for (const char* f : {"depth.txt", "calibration.yaml", "meta.json"}) {
    WriteFileAtomic((dir / f).string(), "x");
  }
  EXPECT_NO_THROW(CheckOutputFolder(dir.string(), OutputKind::kDataset));
  EXPECT_THAT([&] { CheckOutputFolder(dir.string(), OutputKind::kResult); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no trajectory.txt")));
}

TEST(CheckOutputFolder, RefusesFilesForeignFoldersAndInputs) {
  const fs::path dir = TempDir("refuse");
  WriteFileAtomic((dir / "afile.txt").string(), "notes");
  EXPECT_THAT([&] { CheckOutputFolder((dir / "afile.txt").string(), OutputKind::kDataset); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("exists and is not a folder")));
  EXPECT_THAT([&] { CheckOutputFolder(dir.string(), OutputKind::kDataset); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rgbdlab did not write")));
  const fs::path input = dir / "input";
  EXPECT_THAT([&] { CheckOutputFolder((input / "out").string(), OutputKind::kResult, {input}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("lies inside the input")));
  EXPECT_THAT([&] { CheckOutputFolder(dir.string(), OutputKind::kResult, {input.string()}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("holds the input")));
  EXPECT_THAT(
      [&] {
        CheckOutputFolder((dir / "afile.txt").string(), OutputKind::kResult, {}, {"afile.txt"});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("exists and is not a folder")));
  EXPECT_TRUE(IsSameOrInside((dir / "a/../input/x").string(), input.string()));
  EXPECT_FALSE(IsSameOrInside((dir / "input2").string(), input.string()));
}

TEST(RemoveStaleStaging, RemovesOnlyWhatDeadProcessesLeft) {
  const fs::path dir = TempDir("stale");
  fs::create_directories(dir / "out.partial999999999");
  fs::create_directories(dir / ("out.partial" + std::to_string(::getpid())));  // alive: kept
  fs::create_directories(dir / "out.old999999998");  // killed mid-swap: moved back
  RemoveStaleStaging((dir / "out").string());
  EXPECT_FALSE(fs::exists(dir / "out.partial999999999"));
  EXPECT_TRUE(fs::exists(dir / ("out.partial" + std::to_string(::getpid()))));
  EXPECT_FALSE(fs::exists(dir / "out.old999999998"));
  EXPECT_TRUE(fs::is_directory(dir / "out"));
}

TEST(ReplaceFilesTogether, ChangesNothingWhenOneFileCannotBeWritten) {
  const fs::path dir = TempDir("together");
  WriteFileAtomic((dir / "metrics.json").string(), "old");
  fs::create_directories(dir / "map_error.ply");
  EXPECT_THAT(
      [&] {
        ReplaceFilesTogether(
            {{(dir / "metrics.json").string(), "new"}, {(dir / "map_error.ply").string(), "ply"}});
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("map_error.ply: is a folder")));
  EXPECT_EQ(ReadTextFile((dir / "metrics.json").string()), "old");
  fs::remove(dir / "map_error.ply");
  ReplaceFilesTogether(
      {{(dir / "metrics.json").string(), "new"}, {(dir / "map_error.ply").string(), "ply"}});
  EXPECT_EQ(ReadTextFile((dir / "metrics.json").string()), "new");
  EXPECT_EQ(ReadTextFile((dir / "map_error.ply").string()), "ply");
  ReplaceFilesTogether({{(dir / "map_error.ply").string(), "", false}});  // removed
  EXPECT_FALSE(fs::exists(dir / "map_error.ply"));
  EXPECT_EQ(fs::directory_iterator(dir) == fs::directory_iterator(), false);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "metrics.json");  // no temporary or old file left
  }
}

}  // namespace
}  // namespace rgbdlab::io
