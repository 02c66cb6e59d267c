// OpenFace CSV reading: real RAVDESS takes, generated files with known values, and bad input.
#include "formats/openface_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

// An OpenFace-style CSV: ", " separators as FeatureExtraction writes them, extra columns around
// the landmarks, X_i = i + row, Y_i = 100 + i, Z_i = 500 - i. `timestamps` gives the rows.
std::string generated_csv(const std::vector<double>& timestamps,
                          const std::vector<double>& confidence = {},
                          const std::vector<int>& success = {}) {
  std::string s = "frame, face_id, timestamp, confidence, success, gaze_0_x";
  for (char axis : {'X', 'Y', 'Z'}) {
    for (int i = 0; i < 68; ++i) s += std::string(", ") + axis + "_" + std::to_string(i);
  }
  s += ", AU01_r\n";
  for (size_t r = 0; r < timestamps.size(); ++r) {
    s += std::to_string(r + 1) + ", 0, " + std::to_string(timestamps[r]) + ", " +
         std::to_string(confidence.empty() ? 0.98 : confidence[r]) + ", " +
         std::to_string(success.empty() ? 1 : success[r]) + ", 0.1";
    for (int i = 0; i < 68; ++i) s += ", " + std::to_string(i + static_cast<int>(r));
    for (int i = 0; i < 68; ++i) s += ", " + std::to_string(100 + i);
    for (int i = 0; i < 68; ++i) s += ", " + std::to_string(500 - i);
    s += ", 1.5\n";
  }
  return s;
}

std::vector<double> ntsc_timestamps(int count) {
  // Rounded to the millisecond like OpenFace's output: 0, 0.033, 0.067, 0.1, ...
  std::vector<double> t(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i)
    t[static_cast<size_t>(i)] = std::round(i * 1001.0 / 30.0) / 1000.0;
  return t;
}

TEST(OpenFaceCsv, ReadsRealRavdessTake) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  StatusOr<OpenFaceTake> take =
      read_openface_csv(*data / "ravdess" / "actor01" / "01-01-01-01-01-01-01.csv");
  ASSERT_TRUE(take.ok()) << take.status().message();
  const Sequence& seq = take->sequence;
  EXPECT_EQ(seq.num_frames(), 98);
  EXPECT_EQ(seq.num_points(), 68);
  EXPECT_EQ(take->rows_in_file, 98);
  EXPECT_TRUE(seq.topology.empty());
  // 97 frame steps over 3.237 s: the 29.97 fps of the RAVDESS video.
  EXPECT_NEAR(seq.frame_rate, 97.0 / 3.237, 1e-9);
  EXPECT_NEAR(seq.frame_rate, 29.97, 0.01);
  // Values from the file (frame 1 and frame 98): landmark 0, 30 and 67.
  EXPECT_FLOAT_EQ(seq.frames(0, 0), -71.7f);
  EXPECT_FLOAT_EQ(seq.frames(0, 1), -34.6f);
  EXPECT_FLOAT_EQ(seq.frames(0, 2), 1435.1f);
  EXPECT_FLOAT_EQ(seq.frames(0, 3 * 30 + 2), 1358.3f);
  EXPECT_FLOAT_EQ(seq.frames(97, 3 * 67 + 0), -21.5f);
  EXPECT_FLOAT_EQ(seq.frames(97, 3 * 67 + 1), 45.8f);
  EXPECT_FLOAT_EQ(seq.frames(97, 3 * 67 + 2), 1357.6f);
  EXPECT_DOUBLE_EQ(take->timestamps[97], 3.237);
  EXPECT_DOUBLE_EQ(take->confidence[0], 0.98);
  EXPECT_TRUE(take->flagged.empty());
}

TEST(OpenFaceCsv, ReadsEveryRealTake) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*data / "ravdess" / "actor01")) {
    if (entry.path().extension() != ".csv") continue;
    ++files;
    StatusOr<OpenFaceTake> take = read_openface_csv(entry.path());
    ASSERT_TRUE(take.ok()) << take.status().message();
    EXPECT_GT(take->sequence.num_frames(), 90) << entry.path();
    EXPECT_NEAR(take->sequence.frame_rate, 29.97, 0.02) << entry.path();
    EXPECT_TRUE(take->sequence.frames.allFinite());
    // Faces are about 1.3-1.5 m from the camera (Z in mm).
    EXPECT_GT(take->sequence.frames(0, 2), 1000.0f);
  }
  EXPECT_EQ(files, 12);
}

TEST(OpenFaceCsv, MapsColumnsByTrimmedNameIntoInterleavedFrames) {
  StatusOr<OpenFaceTake> take = parse_openface_csv(generated_csv(ntsc_timestamps(5)), "gen.csv");
  ASSERT_TRUE(take.ok()) << take.status().message();
  const Frames& f = take->sequence.frames;
  ASSERT_EQ(f.rows(), 5);
  ASSERT_EQ(f.cols(), 204);
  for (int r = 0; r < 5; ++r) {
    for (int i = 0; i < 68; ++i) {
      EXPECT_EQ(f(r, 3 * i + 0), static_cast<float>(i + r));
      EXPECT_EQ(f(r, 3 * i + 1), static_cast<float>(100 + i));
      EXPECT_EQ(f(r, 3 * i + 2), static_cast<float>(500 - i));
    }
  }
  EXPECT_EQ(take->sequence.name, "gen.csv");
  // 4 steps over 0.133 s (timestamps rounded to ms): 30.08 fps.
  EXPECT_NEAR(take->sequence.frame_rate, 4 / 0.133, 1e-9);
}

TEST(OpenFaceCsv, FrameRateFromTimestampsSurvivesRoundingAndGaps) {
  std::vector<double> t = ntsc_timestamps(301);  // 300 steps of 1/29.97 s, rounded to ms
  Eigen::VectorXd v = Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  StatusOr<double> rate = frame_rate_from_timestamps(v, "t");
  ASSERT_TRUE(rate.ok());
  EXPECT_NEAR(*rate, 30000.0 / 1001.0, 1e-3);

  // Two missing frames (a gap of three steps) leave the count of steps, and the rate, as it was.
  std::vector<double> gapped = t;
  gapped.erase(gapped.begin() + 100, gapped.begin() + 102);
  Eigen::VectorXd g =
      Eigen::Map<Eigen::VectorXd>(gapped.data(), static_cast<Eigen::Index>(gapped.size()));
  rate = frame_rate_from_timestamps(g, "t");
  ASSERT_TRUE(rate.ok());
  EXPECT_NEAR(*rate, 30000.0 / 1001.0, 1e-3);

  Eigen::VectorXd one(1);
  one << 0.0;
  rate = frame_rate_from_timestamps(one, "t.csv");
  ASSERT_FALSE(rate.ok());
  EXPECT_EQ(rate.status().message(),
            "t.csv: cannot measure the frame rate from 1 frame, give it explicitly");
}

TEST(OpenFaceCsv, GivenFrameRateOverridesTimestamps) {
  OpenFaceOptions options;
  options.frame_rate = 25.0;
  StatusOr<OpenFaceTake> take =
      parse_openface_csv(generated_csv(ntsc_timestamps(3)), "gen.csv", options);
  ASSERT_TRUE(take.ok());
  EXPECT_EQ(take->sequence.frame_rate, 25.0);
}

TEST(OpenFaceCsv, FlagsKeepsDropsOrRefusesLowConfidenceFrames) {
  const std::vector<double> t = ntsc_timestamps(6);
  const std::string csv =
      generated_csv(t, {0.98, 0.97, 0.40, 0.95, 0.90, 0.99}, {1, 1, 1, 0, 1, 1});

  // Default: threshold 0 flags only the failed frame (row 3, frame 4) and keeps it.
  StatusOr<OpenFaceTake> take = parse_openface_csv(csv, "c.csv");
  ASSERT_TRUE(take.ok()) << take.status().message();
  EXPECT_EQ(take->sequence.num_frames(), 6);
  ASSERT_EQ(take->flagged.size(), 1u);
  EXPECT_EQ(take->flagged[0].row, 3);
  EXPECT_EQ(take->flagged[0].frame, 4);
  EXPECT_EQ(take->flagged[0].line, 5);
  EXPECT_TRUE(take->flagged[0].failed);

  OpenFaceOptions options;
  options.min_confidence = 0.8;
  options.low_confidence = LowConfidencePolicy::kDrop;
  take = parse_openface_csv(csv, "c.csv", options);
  ASSERT_TRUE(take.ok()) << take.status().message();
  ASSERT_EQ(take->sequence.num_frames(), 4);
  ASSERT_EQ(take->flagged.size(), 2u);
  EXPECT_EQ(take->flagged[0].frame, 3);
  EXPECT_FALSE(take->flagged[0].failed);
  EXPECT_DOUBLE_EQ(take->flagged[0].confidence, 0.40);
  EXPECT_EQ(take->flagged[1].frame, 4);
  // Rows 0, 1, 4, 5 remain: X_0 = row.
  EXPECT_EQ(take->sequence.frames(2, 0), 4.0f);
  EXPECT_EQ(take->sequence.frames(3, 0), 5.0f);
  EXPECT_DOUBLE_EQ(take->timestamps[2], t[4]);
  EXPECT_EQ(take->rows_in_file, 6);
  // The frame rate still comes from every row's timestamp.
  EXPECT_NEAR(take->sequence.frame_rate, 30000.0 / 1001.0, 0.05);

  options.low_confidence = LowConfidencePolicy::kError;
  take = parse_openface_csv(csv, "c.csv", options);
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "c.csv:4: frame 3 has confidence 0.4, below the minimum 0.8");
  options.min_confidence = 0.0;
  take = parse_openface_csv(csv, "c.csv", options);
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "c.csv:5: frame 4: OpenFace lost the face (success = 0)");

  options.min_confidence = 0.999;
  options.low_confidence = LowConfidencePolicy::kDrop;
  take = parse_openface_csv(csv, "c.csv", options);
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(),
            "c.csv: all 6 frames are below the minimum confidence 0.999 or failed");
}

TEST(OpenFaceCsv, TruncatedRowNamesLineAndLandmarkCount) {
  std::string csv = generated_csv(ntsc_timestamps(3));
  // Cut the last row after 201 landmark values: 6 leading columns + 201.
  size_t pos = csv.rfind('\n', csv.size() - 2) + 1;
  for (int commas = 0; commas < 6 + 201; ++commas) pos = csv.find(',', pos) + 1;
  csv.resize(pos - 1);
  StatusOr<OpenFaceTake> take = parse_openface_csv(csv, "take_03.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(take.status().message(), "take_03.csv:4: 204 landmark columns expected, found 201");
}

TEST(OpenFaceCsv, RowWithExtraOrMissingTrailingColumns) {
  std::string csv = generated_csv(ntsc_timestamps(2));
  std::string longer = csv.substr(0, csv.size() - 1) + ", 7, 8\n";
  StatusOr<OpenFaceTake> take = parse_openface_csv(longer, "a.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "a.csv:3: 211 columns expected (as in the header), found 213");
  // Dropping the last column (AU01_r, after the landmarks) keeps all landmarks.
  std::string shorter = csv.substr(0, csv.rfind(',')) + "\n";
  take = parse_openface_csv(shorter, "a.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "a.csv:3: 211 columns expected (as in the header), found 210");
}

TEST(OpenFaceCsv, NamesMissingColumns) {
  std::string csv = generated_csv(ntsc_timestamps(2));
  for (const char* column : {" timestamp,", " Y_7,", " Z_67,"}) {
    csv.replace(csv.find(column), std::string(column).size(), " other,");
  }
  // The renames give three columns called 'other'; give them distinct names.
  csv.replace(csv.find("other"), 5, "other1");
  csv.replace(csv.find(" other,"), 7, " other2,");
  StatusOr<OpenFaceTake> take = parse_openface_csv(csv, "m.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(),
            "m.csv:1: missing columns 'timestamp', 'Y_7', 'Z_67' (an OpenFace 2 CSV header with "
            "timestamp and X_0..X_67, Y_0..Y_67, Z_0..Z_67 is expected)");
}

TEST(OpenFaceCsv, NamesColumnOfNonNumericValue) {
  std::string csv = generated_csv(ntsc_timestamps(3));
  // Third data row (line 4), landmark Y_2 = "102".
  size_t row = csv.find('\n', csv.find('\n', csv.find('\n') + 1) + 1) + 1;
  size_t pos = csv.find(", 102,", row);
  csv.replace(pos, 6, ", 1o2,");
  StatusOr<OpenFaceTake> take = parse_openface_csv(csv, "n.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "n.csv:4: column 'Y_2': expected a finite number, got '1o2'");
}

TEST(OpenFaceCsv, RefusesEmptyHeaderOnlyAndDuplicateColumns) {
  StatusOr<OpenFaceTake> take = parse_openface_csv("", "e.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "e.csv: empty file, expected an OpenFace CSV header");
  take = parse_openface_csv("\n  \n", "e.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "e.csv: empty file, expected an OpenFace CSV header");

  std::string csv = generated_csv(ntsc_timestamps(2));
  take = parse_openface_csv(csv.substr(0, csv.find('\n') + 1), "h.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "h.csv: no frames after the header");

  std::string dup = csv;
  dup.replace(dup.find("gaze_0_x"), 8, "X_3");
  take = parse_openface_csv(dup, "d.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(), "d.csv:1: column 'X_3' appears twice (columns 6 and 10)");

  testing::TempDir dir;
  take = read_openface_csv(dir / "absent.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().code(), ErrorCode::kNotFound);
}

TEST(OpenFaceCsv, RefusesTimestampsThatDoNotIncrease) {
  std::vector<double> t = {0.0, 0.033, 0.033, 0.1};
  StatusOr<OpenFaceTake> take = parse_openface_csv(generated_csv(t), "s.csv");
  ASSERT_FALSE(take.ok());
  EXPECT_EQ(take.status().message(),
            "s.csv:4: timestamp 0.033 s is not after the previous frame's 0.033 s");
}

TEST(OpenFaceCsv, AcceptsCrlfAndBom) {
  std::string csv = generated_csv(ntsc_timestamps(3));
  std::string crlf = "\xEF\xBB\xBF";
  for (char c : csv) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  StatusOr<OpenFaceTake> take = parse_openface_csv(crlf, "w.csv");
  ASSERT_TRUE(take.ok()) << take.status().message();
  EXPECT_EQ(take->sequence.num_frames(), 3);
  EXPECT_EQ(take->sequence.frames(2, 3 * 67 + 2), 433.0f);
}

}  // namespace
}  // namespace exvis::formats
