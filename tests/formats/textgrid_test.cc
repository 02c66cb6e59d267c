// Praat TextGrid reading in both text forms and encodings, tier choice, bad input, round trips.
#include "formats/textgrid.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

// What Montreal Forced Aligner writes for "dogs": a words tier and a phones tier, silence as "".
constexpr const char* kLongForm = R"(File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0 
xmax = 1.2 
tiers? <exists> 
size = 3 
item []: 
    item [1]:
        class = "IntervalTier" 
        name = "words" 
        xmin = 0 
        xmax = 1.2 
        intervals: size = 3 
        intervals [1]:
            xmin = 0 
            xmax = 0.31 
            text = "" 
        intervals [2]:
            xmin = 0.31 
            xmax = 0.86 
            text = "dogs" 
        intervals [3]:
            xmin = 0.86 
            xmax = 1.2 
            text = "" 
    item [2]:
        class = "IntervalTier" 
        name = "phones" 
        xmin = 0 
        xmax = 1.2 
        intervals: size = 6 
        intervals [1]:
            xmin = 0 
            xmax = 0.31 
            text = "" 
        intervals [2]:
            xmin = 0.31 
            xmax = 0.42 
            text = "D" 
        intervals [3]:
            xmin = 0.42 
            xmax = 0.6 
            text = "AA1" 
        intervals [4]:
            xmin = 0.6 
            xmax = 0.7 
            text = "G" 
        intervals [5]:
            xmin = 0.7 
            xmax = 0.86 
            text = "Z" 
        intervals [6]:
            xmin = 0.86 
            xmax = 1.2 
            text = "" 
    item [3]:
        class = "TextTier" 
        name = "bell" 
        xmin = 0 
        xmax = 1.2 
        points: size = 1 
        points [1]:
            number = 0.5 
            mark = "ding" 
)";

// The same TextGrid in Praat's short text form, with a comment.
constexpr const char* kShortForm = R"(File type = "ooTextFile"
Object class = "TextGrid"

0
1.2
<exists>
3
"IntervalTier"
"words"
0
1.2
3
0
0.31
""
0.31
0.86
"dogs"
0.86
1.2
""
"IntervalTier"
"phones" ! the tier MFA writes
0
1.2
6
0
0.31
""
0.31
0.42
"D"
0.42
0.6
"AA1"
0.6
0.7
"G"
0.7
0.86
"Z"
0.86
1.2
""
"TextTier"
"bell"
0
1.2
1
0.5
"ding"
)";

void expect_dogs_phones(const Annotation& a, bool with_silence) {
  const std::vector<std::string> labels =
      with_silence ? std::vector<std::string>{"", "D", "AA1", "G", "Z", ""}
                   : std::vector<std::string>{"D", "AA1", "G", "Z"};
  ASSERT_EQ(a.segments.size(), labels.size());
  for (size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(a.segments[i].label, labels[i]) << i;
  const Segment& aa = a.segments[with_silence ? 2 : 1];
  EXPECT_DOUBLE_EQ(aa.start, 0.42);
  EXPECT_DOUBLE_EQ(aa.end, 0.6);
}

// Replaces the first occurrence of `from` in `s`.
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string utf16(const std::string& utf8, bool big_endian, bool bom) {
  std::string out = encode_text(utf8, big_endian ? TextEncoding::kUtf16Be : TextEncoding::kUtf16Le);
  return bom ? out : out.substr(2);
}

TEST(TextGrid, ReadsLongFormPhonesTierByDefault) {
  StatusOr<TextGrid> grid = parse_textgrid(kLongForm, "dogs.TextGrid");
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  ASSERT_EQ(grid->tiers.size(), 3u);
  EXPECT_EQ(grid->tiers[2].name, "bell");
  EXPECT_FALSE(grid->tiers[2].is_interval);
  ASSERT_EQ(grid->tiers[2].points.size(), 1u);
  EXPECT_EQ(grid->tiers[2].points[0].mark, "ding");
  EXPECT_DOUBLE_EQ(grid->xmax, 1.2);
  StatusOr<Annotation> phones = textgrid_annotation(*grid);
  ASSERT_TRUE(phones.ok()) << phones.status().message();
  expect_dogs_phones(*phones, true);
  EXPECT_EQ(phones->name, "dogs.TextGrid");
}

TEST(TextGrid, ShortFormGivesTheSameTiers) {
  StatusOr<TextGrid> grid = parse_textgrid(kShortForm, "short.TextGrid");
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  StatusOr<Annotation> phones = textgrid_annotation(*grid);
  ASSERT_TRUE(phones.ok()) << phones.status().message();
  expect_dogs_phones(*phones, true);
  // Lines are kept: interval 3 of the phones tier ("AA1") starts on line 33.
  EXPECT_EQ(grid->tiers[1].intervals[2].line, 33);
}

TEST(TextGrid, ChoosesTierByNameOrNumberAndSkipsSilenceOnRequest) {
  StatusOr<TextGrid> grid = parse_textgrid(kLongForm, "dogs.TextGrid");
  ASSERT_TRUE(grid.ok());
  TextGridOptions options;
  options.tier = "words";
  options.keep_silence = false;
  StatusOr<Annotation> words = textgrid_annotation(*grid, options);
  ASSERT_TRUE(words.ok());
  ASSERT_EQ(words->segments.size(), 1u);
  EXPECT_EQ(words->segments[0].label, "dogs");

  options = {};
  options.tier_number = 2;
  options.keep_silence = false;
  StatusOr<Annotation> phones = textgrid_annotation(*grid, options);
  ASSERT_TRUE(phones.ok());
  expect_dogs_phones(*phones, false);

  options = {};
  options.silence_label = "sil";
  phones = textgrid_annotation(*grid, options);
  ASSERT_TRUE(phones.ok());
  EXPECT_EQ(phones->segments.front().label, "sil");
  EXPECT_EQ(phones->segments.back().label, "sil");

  options = {};
  options.tier = "phonemes";
  StatusOr<Annotation> missing = textgrid_annotation(*grid, options);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::kNotFound);
  EXPECT_EQ(missing.status().message(),
            "dogs.TextGrid: no tier named 'phonemes' (tiers: 'words', 'phones', 'bell')");
  options.tier_number = 4;
  missing = textgrid_annotation(*grid, options);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(),
            "dogs.TextGrid: tier number 4 requested, the file has 3 tiers");
  options = {};
  options.tier = "bell";
  StatusOr<Annotation> points = textgrid_annotation(*grid, options);
  ASSERT_FALSE(points.ok());
  EXPECT_EQ(points.status().message(),
            "dogs.TextGrid:58: tier 'bell' is a point tier (TextTier), expected an interval tier");
}

TEST(TextGrid, MatchesSpeakerPrefixedMfaTierNames) {
  std::string one = replaced(kLongForm, "\"phones\"", "\"spk01 - phones\"");
  StatusOr<TextGrid> grid = parse_textgrid(one, "mfa.TextGrid");
  ASSERT_TRUE(grid.ok());
  StatusOr<Annotation> phones = textgrid_annotation(*grid);
  ASSERT_TRUE(phones.ok()) << phones.status().message();
  expect_dogs_phones(*phones, true);

  std::string two = replaced(one, "\"words\"", "\"spk02 - phones\"");
  grid = parse_textgrid(two, "mfa.TextGrid");
  ASSERT_TRUE(grid.ok());
  phones = textgrid_annotation(*grid);
  ASSERT_FALSE(phones.ok());
  EXPECT_EQ(phones.status().message(),
            "mfa.TextGrid: 2 tiers match 'phones': 'spk02 - phones', 'spk01 - phones'; give the "
            "full tier name");
}

TEST(TextGrid, ReadsUtf16WithAndWithoutByteOrderMark) {
  // Praat writes UTF-16 when a label is not ASCII: here IPA "ɑː" and a surrogate pair (U+1D11E).
  std::string text = replaced(kLongForm, "\"AA1\"", "\"\xC9\x91\xCB\x90\"");
  text = replaced(text, "\"dogs\"", "\"d\xF0\x9D\x84\x9E\"");
  for (bool big : {true, false}) {
    for (bool bom : {true, false}) {
      StatusOr<TextGrid> grid = parse_textgrid(utf16(text, big, bom), "u.TextGrid");
      ASSERT_TRUE(grid.ok()) << grid.status().message();
      StatusOr<Annotation> phones = textgrid_annotation(*grid);
      ASSERT_TRUE(phones.ok());
      EXPECT_EQ(phones->segments[2].label, "\xC9\x91\xCB\x90") << big << bom;
      EXPECT_EQ(grid->tiers[0].intervals[1].text, "d\xF0\x9D\x84\x9E");
    }
  }
  // UTF-8 with a byte-order mark.
  StatusOr<TextGrid> grid = parse_textgrid("\xEF\xBB\xBF" + text, "u8.TextGrid");
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  EXPECT_EQ(grid->tiers[1].intervals[2].text, "\xC9\x91\xCB\x90");
}

TEST(TextGrid, UnescapesDoubledQuotesAndReadsLabelsWithoutSpaces) {
  std::string text = replaced(kShortForm, "\"dogs\"", "\"say \"\"dogs\"\"\"");
  text = replaced(text, "0.31\n0.86", "0.31 0.86");
  StatusOr<TextGrid> grid = parse_textgrid(text, "q.TextGrid");
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  EXPECT_EQ(grid->tiers[0].intervals[1].text, "say \"dogs\"");
  StatusOr<TextGrid> tight =
      parse_textgrid(replaced(kLongForm, "xmax = 1.2 \ntiers?", "xmax=1.2\ntiers?"), "t.TextGrid");
  ASSERT_TRUE(tight.ok()) << tight.status().message();
  EXPECT_DOUBLE_EQ(tight->xmax, 1.2);
}

TEST(TextGrid, RefusesOverlappingOutOfOrderAndEmptyIntervalsNamingTheLine) {
  // Phones interval 3 starts at 0.4, inside interval 2 (0.31-0.42); its xmin is on line 42.
  std::string overlap = replaced(kLongForm, "xmin = 0.42 \n            xmax = 0.6",
                                 "xmin = 0.4 \n            xmax = 0.6");
  StatusOr<Annotation> a = textgrid_annotation(*parse_textgrid(overlap, "o.TextGrid"));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "o.TextGrid:42: interval 3 of tier 'phones' starts at 0.4 s, before interval 2 ends "
            "(0.42 s)");

  std::string order = replaced(kLongForm, "xmin = 0.42 \n            xmax = 0.6",
                               "xmin = 0.2 \n            xmax = 0.3");
  a = textgrid_annotation(*parse_textgrid(order, "o.TextGrid"));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "o.TextGrid:42: interval 3 of tier 'phones' (0.2-0.3 s) is out of order: it starts "
            "before interval 2 (0.31-0.42 s)");

  std::string empty = replaced(kLongForm, "xmin = 0.42 \n            xmax = 0.6",
                               "xmin = 0.42 \n            xmax = 0.42");
  a = textgrid_annotation(*parse_textgrid(empty, "e.TextGrid"));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(
      a.status().message(),
      "e.TextGrid:42: interval 3 of tier 'phones' ends at 0.42 s, not after its start 0.42 s");

  std::string outside = replaced(
      kLongForm, "xmin = 0.86 \n            xmax = 1.2 \n            text = \"\" \n    item [3]",
      "xmin = 0.86 \n            xmax = 1.5 \n            text = \"\" \n    item [3]");
  a = textgrid_annotation(*parse_textgrid(outside, "x.TextGrid"));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "x.TextGrid:54: interval 6 of tier 'phones' ends at 1.5 s, after the tier's end 1.2 s");
}

TEST(TextGrid, RefusesTruncatedEmptyAndForeignFiles) {
  std::string text = kLongForm;
  const size_t cut = text.find("text = \"AA1\"");
  StatusOr<TextGrid> grid = parse_textgrid(text.substr(0, cut), "cut.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(),
            "cut.TextGrid:44: file ends early, expected the text of interval 3 of tier 'phones'");
  grid = parse_textgrid(text.substr(0, cut + 10), "cut.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(),
            "cut.TextGrid:44: string is not closed (a '\"' is missing before the end of the file)");

  grid = parse_textgrid(replaced(kShortForm, "0.6\n0.7", "0.6\n\"G\""), "bad.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(),
            "bad.TextGrid:37: expected the end time of interval 4 of tier 'phones', found the "
            "string \"G\"");

  grid = parse_textgrid("", "empty.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(), "empty.TextGrid: empty file, expected a TextGrid");
  grid = parse_textgrid(replaced(kLongForm, "\"TextGrid\"", "\"PitchTier\""), "p.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(), "p.TextGrid:2: object class 'PitchTier', expected 'TextGrid'");
  grid = parse_textgrid("ooBinaryFile\x08TextGrid...", "b.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().code(), ErrorCode::kUnsupported);
  grid = parse_textgrid(replaced(kLongForm, "\"dogs\"", "\"d\xE9gs\""), "latin1.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(),
            "latin1.TextGrid:22: invalid UTF-8 (byte 0xe9); save the file as UTF-8 or UTF-16");
  grid = parse_textgrid(utf16(kLongForm, true, true).substr(0, 101), "odd.TextGrid");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().message(),
            "odd.TextGrid: UTF-16 text has an odd number of bytes (99), the file is truncated");
}

TEST(TextGrid, WritesLongAndShortFormsThatReadBack) {
  Annotation phones;
  phones.segments = {{"D", 0.31, 0.42}, {"AA1", 0.42, 0.6}, {"G", 0.6, 0.7}, {"Z", 0.7, 0.86}};
  Annotation words;
  words.segments = {{"dogs", 0.31, 0.86}};
  const std::vector<AnnotationTier> tiers = {{"words", words}, {"phones", phones}};
  testing::TempDir dir;
  for (bool short_form : {false, true}) {
    for (TextEncoding encoding :
         {TextEncoding::kUtf8, TextEncoding::kUtf16Be, TextEncoding::kUtf16Le}) {
      TextGridWriteOptions options;
      options.short_form = short_form;
      options.encoding = encoding;
      options.xmax = 1.2;
      const auto path = dir / "w.TextGrid";
      ASSERT_TRUE(write_textgrid(path, tiers, options).ok());
      StatusOr<Annotation> back = read_textgrid(path);
      ASSERT_TRUE(back.ok()) << back.status().message();
      // The gaps became silence: before D and after Z.
      expect_dogs_phones(*back, true);
      EXPECT_DOUBLE_EQ(back->segments.back().end, 1.2);
      TextGridOptions w;
      w.tier = "words";
      w.keep_silence = false;
      StatusOr<Annotation> back_words = read_textgrid(path, w);
      ASSERT_TRUE(back_words.ok());
      ASSERT_EQ(back_words->segments.size(), 1u);
      EXPECT_EQ(back_words->segments[0].label, "dogs");
    }
  }
  // The long form is what Praat writes: compare with the hand-written file (tiers 1 and 2).
  TextGridWriteOptions options;
  options.xmax = 1.2;
  StatusOr<std::string> text = format_textgrid(tiers, options);
  ASSERT_TRUE(text.ok());
  std::string expected = kLongForm;
  expected = replaced(expected, "size = 3 \n", "size = 2 \n");
  expected = expected.substr(0, expected.find("    item [3]:"));
  EXPECT_EQ(*text, expected);
  int entries = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary left behind
}

TEST(TextGrid, WriterRefusesOverlapsAndKeepsQuotes) {
  Annotation bad;
  bad.segments = {{"a", 0.0, 0.5}, {"b", 0.4, 0.9}};
  StatusOr<std::string> text = format_textgrid({{"phones", bad}});
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().message(),
            "tier 'phones': segment 2 ('b') starts at 0.4 s, before segment 1 ends (0.5 s)");
  bad.segments = {{"a", 0.5, 0.5}};
  text = format_textgrid({{"phones", bad}});
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().message(),
            "tier 'phones': segment 1 ('a') ends at 0.5 s, not after its start 0.5 s");
  testing::TempDir dir;
  Status s = write_textgrid(dir / "x.TextGrid", {{"phones", bad}});
  EXPECT_EQ(s.message(),
            (dir / "x.TextGrid").string() +
                ": tier 'phones': segment 1 ('a') ends at 0.5 s, not after its start 0.5 s");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.TextGrid"));

  Annotation quoted;
  quoted.segments = {{"say \"hi\"", 0.0, 0.25}};
  text = format_textgrid({{"words", quoted}});
  ASSERT_TRUE(text.ok());
  StatusOr<TextGrid> grid = parse_textgrid(*text, "q");
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->tiers[0].intervals[0].text, "say \"hi\"");
  EXPECT_DOUBLE_EQ(grid->xmax, 0.25);
}

}  // namespace
}  // namespace exvis::formats
