// Phones from text through libespeak-ng, mapped onto ARPAbet by the data table.
#include "models/viseme/text_to_phones.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "models/viseme/phone_set.h"
#include "tests/support/test_data.h"

namespace exvis::viseme {
namespace {

std::string non_silent(const Annotation& a) {
  std::string out;
  for (const Segment& s : a.segments) {
    if (s.label != "sil") out += (out.empty() ? "" : " ") + s.label;
  }
  return out;
}

TEST(TextToPhones, ExampleSentenceInArpabetWithTimesAndAudio) {
  ASSERT_TRUE(espeak_available()) << "exvis was built without libespeak-ng";
  StatusOr<SpokenText> s = speak_text("Kids are talking by the door", {});
  ASSERT_TRUE(s.ok()) << s.status().message();
  // The CMU dictionary has "k ih d z aa r t ao k ih ng b ay dh ah d ao r"; espeak-ng's en-us
  // r-coloured vowels (A@, o@) carry the r.
  EXPECT_EQ(non_silent(s->phones), "k ih d z aa t ao k ih ng b ay dh ah d ao");
  ASSERT_FALSE(s->phones.segments.empty());
  EXPECT_EQ(s->phones.segments.front().start, 0.0);
  for (size_t i = 1; i < s->phones.segments.size(); ++i) {
    EXPECT_EQ(s->phones.segments[i].start, s->phones.segments[i - 1].end) << i;
    EXPECT_LT(s->phones.segments[i].start, s->phones.segments[i].end) << i;
  }
  const double audio = static_cast<double>(s->samples.size()) / s->sample_rate;
  EXPECT_GT(audio, 1.0);
  EXPECT_DOUBLE_EQ(s->phones.segments.back().end, audio);
  // The same text gives the same phones, timed to within espeak-ng's millisecond events.
  StatusOr<SpokenText> again = speak_text("Kids are talking by the door", {});
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->phones.segments.size(), s->phones.segments.size());
  for (size_t i = 0; i < s->phones.segments.size(); ++i) {
    EXPECT_EQ(again->phones.segments[i].label, s->phones.segments[i].label);
    EXPECT_NEAR(again->phones.segments[i].start, s->phones.segments[i].start, 0.0021);
  }
}

TEST(TextToPhones, EmptyTextAndUnmappedPhonemesAreErrors) {
  StatusOr<SpokenText> empty = speak_text("  \n", {});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().message(), "nothing to say: the text is empty");
  if (!espeak_available()) GTEST_FAIL() << "exvis was built without libespeak-ng";
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "small.tsv", "# only k\nk\tk\n").ok());
  SpeakOptions o;
  o.mapping = dir / "small.tsv";
  StatusOr<SpokenText> s = speak_text("kids", o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("small.tsv: no ARPAbet phone for the espeak-ng phoneme 'I'"),
            std::string::npos)
      << s.status().message();
  std::map<std::string, std::string> table = {{"A:", "aa"}};
  std::string phone;
  ASSERT_TRUE(map_espeak_phoneme("'A:", table, "t", phone).ok());
  EXPECT_EQ(phone, "aa");  // stress marks are not phones
  ASSERT_TRUE(map_espeak_phoneme("_:", table, "t", phone).ok());
  EXPECT_EQ(phone, "sil");
  EXPECT_FALSE(speak_text("hello", SpeakOptions{"no-such-voice", 160, {}}).ok());
}

TEST(TextToPhones, TheShippedTableIsReadable) {
  StatusOr<std::filesystem::path> path = find_data_file("espeak_arpabet.tsv");
  ASSERT_TRUE(path.ok()) << path.status().message();
  StatusOr<std::map<std::string, std::string>> table = read_mapping(*path);
  ASSERT_TRUE(table.ok()) << table.status().message();
  EXPECT_EQ(table->at("tS"), "ch");
  EXPECT_EQ(table->at("aI"), "ay");
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "dup.tsv", "a\tae\nb\tb\na\tah\n").ok());
  StatusOr<std::map<std::string, std::string>> dup = read_mapping(dir / "dup.tsv");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("dup.tsv:3: 'a' is already mapped on line 1"),
            std::string::npos)
      << dup.status().message();
  EXPECT_FALSE(find_data_file("absent.tsv").ok());
}

}  // namespace
}  // namespace exvis::viseme
