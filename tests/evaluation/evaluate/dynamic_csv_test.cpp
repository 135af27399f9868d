#include "evaluation/evaluate/dynamic_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rgbdlab::eval {
namespace {

using ::testing::HasSubstr;

TEST(DynamicCsv, RoundTripsItsRows) {
  std::vector<DynamicRow> rows(2);
  rows[0].stamp_ns = 1'033'333'333;
  rows[0].masked_pixels = 12;
  rows[0].detector_ms = 4.25;
  rows[0].boxes = {{1, 2, 30, 40, 0.5}, {5, 6, 7, 8, 2.25}};
  rows[1].stamp_ns = 1'066'666'667;
  rows[1].dropped = true;
  const std::string text = FormatDynamicCsv(rows);
  EXPECT_THAT(text, HasSubstr("1 2 30 40 0.5;5 6 7 8 2.25"));
  const std::vector<DynamicRow> back = ParseDynamicCsv(text, "dynamic.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].stamp_ns, rows[0].stamp_ns);
  EXPECT_EQ(back[0].masked_pixels, 12);
  EXPECT_DOUBLE_EQ(back[0].detector_ms, 4.25);
  ASSERT_EQ(back[0].boxes.size(), 2u);
  EXPECT_EQ(back[0].boxes[1].height, 8);
  EXPECT_DOUBLE_EQ(back[0].boxes[1].score, 2.25);
  EXPECT_TRUE(back[1].dropped);
  EXPECT_TRUE(back[1].boxes.empty());
  EXPECT_EQ(FormatDynamicCsv(back), text);
}

TEST(DynamicCsv, ErrorsNameTheFileAndLine) {
  const std::string header = std::string(kDynamicCsvHeader) + "\n";
  for (const auto& [body, what] :
       std::vector<std::pair<std::string, std::string>>{{"1.0,2,0,1.0,\n", "dropped"},
                                                        {"1.0,0,0,1.0,1 2 3\n", "box"},
                                                        {"1.0,0,x,1.0,\n", "masked_pixels"},
                                                        {"1.0,0,0\n", "fields"}}) {
    try {
      ParseDynamicCsv(header + body, "R/dynamic.csv");
      ADD_FAILURE() << body;
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr("R/dynamic.csv:2")) << body;
      EXPECT_THAT(e.what(), HasSubstr(what)) << body;
    }
  }
  EXPECT_THROW(ParseDynamicCsv("timestamp\n", "d.csv"), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::eval
