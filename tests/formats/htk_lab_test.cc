// HTK / HTS .lab reading and writing: known segments, round trips and bad input.
#include "formats/htk_lab.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

TEST(HtkLab, ReadsTimesIn100NanosecondUnitsAndIgnoresExtraColumns) {
  const std::string lab =
      "0 3100000 sil\n"
      "3100000 4200000 d -12.5 dogs\r\n"
      "\n"
      "4200000 6000000 aa1\n"
      "  6000000   7000000   g  \n"
      "8600000 12000000 sil\n";  // a gap 0.7-0.86 s is allowed
  StatusOr<Annotation> a = parse_htk_lab(lab, "dogs.lab");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->segments.size(), 5u);
  EXPECT_EQ(a->segments[1].label, "d");
  EXPECT_EQ(a->segments[1].start, 0.31);  // 3100000 / 1e7 is exactly the double nearest 0.31
  EXPECT_EQ(a->segments[1].end, 0.42);
  EXPECT_EQ(a->segments[3].label, "g");
  EXPECT_EQ(a->segments[4].start, 0.86);
  EXPECT_EQ(a->segments[4].end, 1.2);
  EXPECT_EQ(a->name, "dogs.lab");

  HtkLabOptions seconds;
  seconds.units_per_second = 1.0;
  a = parse_htk_lab("0 0.31 sil\n0.31 0.42 d\n", "s.lab", seconds);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->segments[1].end, 0.42);
}

TEST(HtkLab, RoundTripsThroughTheWriter) {
  Annotation a;
  a.segments = {{"sil", 0.0, 0.31}, {"d", 0.31, 0.42}, {"aa1", 0.42, 0.6},
                {"g", 0.6, 0.7},    {"z", 0.7, 0.86},  {"sil", 0.86, 1.2}};
  StatusOr<std::string> text = format_htk_lab(a);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text->substr(0, 30), "0 3100000 sil\n3100000 4200000 ");
  testing::TempDir dir;
  ASSERT_TRUE(write_htk_lab(dir / "a.lab", a).ok());
  StatusOr<Annotation> back = read_htk_lab(dir / "a.lab");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->segments.size(), a.segments.size());
  for (size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(back->segments[i].label, a.segments[i].label);
    EXPECT_EQ(back->segments[i].start, a.segments[i].start);
    EXPECT_EQ(back->segments[i].end, a.segments[i].end);
  }
}

TEST(HtkLab, RefusesOverlapsEmptySegmentsAndMalformedLinesNamingTheLine) {
  StatusOr<Annotation> a = parse_htk_lab("0 3100000 sil\n3000000 4200000 d\n", "o.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(
      a.status().message(),
      "o.lab:2: segment 'd' starts at 0.3 s, before the previous segment 'sil' ends (0.31 s)");
  a = parse_htk_lab("0 3100000 sil\n4200000 4200000 d\n", "e.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "e.lab:2: segment 'd' ends at 0.42 s, not after its start 0.42 s");
  a = parse_htk_lab("0 3100000 sil\n3100000 4200000\n", "m.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "m.lab:2: expected 'start end label' (times in 100 ns units), got '3100000 4200000'");
  a = parse_htk_lab("0 3100000 sil\nsil d aa\n", "m.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "m.lab:2: expected 'start end label' (times in 100 ns units), got 'sil d aa'");
  a = parse_htk_lab("0 31000x0 sil\n", "m.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "m.lab:1: expected 'start end label' (times in 100 ns units), got '0 31000x0 sil'");
  a = parse_htk_lab("#!MLF!#\n\"*/a.lab\"\n0 1 sil\n.\n", "all.mlf");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), ErrorCode::kUnsupported);
  a = parse_htk_lab(" \n\n", "empty.lab");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(), "empty.lab: empty file, expected segments");
}

TEST(HtkLab, WriterRefusesWhatALabFileCannotHold) {
  Annotation a;
  a.segments = {{"", 0.0, 0.3}};
  StatusOr<std::string> text = format_htk_lab(a);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().message(),
            "segment 1 (''): a .lab label must be one word without spaces");
  a.segments = {{"a", 0.0, 0.3}, {"b", 0.2, 0.4}};
  text = format_htk_lab(a);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().message(),
            "segment 2 ('b') starts at 0.2 s, before the previous segment ends");
}

}  // namespace
}  // namespace exvis::formats
