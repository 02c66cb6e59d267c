// Completion records: a record matches only the input, configuration and files it describes.
#include "pipeline/batch/completion.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "base/sha256.h"
#include "tests/support/test_data.h"

namespace exvis::batch {
namespace {

namespace fs = std::filesystem;

TEST(Completion, MatchesOnlyWhatItDescribes) {
  exvis::testing::TempDir dir;
  const fs::path out = dir / "a.glb";
  ASSERT_TRUE(write_file_atomically(out, "glb bytes").ok());
  StatusOr<CompletedFile> file = describe_file(out);
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(file->bytes, 9u);
  EXPECT_EQ(file->sha256, sha256_hex("glb bytes"));

  const Completion expected{"a", "in-sha", "cfg-sha", {}};
  const fs::path record = completion_path(out);
  EXPECT_EQ(record, dir / "a.glb.done.json");
  EXPECT_EQ(check_completion(record, expected), "no completion record");
  Completion done = expected;
  done.files.push_back(*file);
  ASSERT_TRUE(write_completion(record, done).ok());
  EXPECT_EQ(check_completion(record, expected), "");

  EXPECT_EQ(check_completion(record, Completion{"a", "other", "cfg-sha", {}}), "the input changed");
  EXPECT_EQ(check_completion(record, Completion{"a", "in-sha", "other", {}}), "the configuration changed");
  EXPECT_NE(check_completion(record, Completion{"b", "in-sha", "cfg-sha", {}}), "");

  ASSERT_TRUE(write_file_atomically(out, "glb byteZ").ok());  // same size, other bytes
  EXPECT_EQ(check_completion(record, expected), out.string() + ": checksum differs");
  ASSERT_TRUE(write_file_atomically(out, "glb").ok());
  EXPECT_EQ(check_completion(record, expected), out.string() + ": size differs");
  fs::remove(out);
  EXPECT_EQ(check_completion(record, expected), out.string() + ": missing");

  ASSERT_TRUE(write_file_atomically(record, "{\"id\": \"a\", trunc").ok());
  EXPECT_NE(check_completion(record, expected).find("unreadable completion record"), std::string::npos);
}

TEST(Completion, FolderChecksumFollowsNamesAndBytes) {
  exvis::testing::TempDir dir;
  fs::create_directories(dir / "frames");
  ASSERT_TRUE(write_file_atomically(dir / "frames/f000.obj", "v 0 0 0\n").ok());
  ASSERT_TRUE(write_file_atomically(dir / "frames/f001.obj", "v 1 0 0\n").ok());
  StatusOr<std::string> a = input_checksum(dir / "frames");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*input_checksum(dir / "frames"), *a);
  ASSERT_TRUE(write_file_atomically(dir / "frames/f001.obj", "v 1 0 1\n").ok());
  StatusOr<std::string> b = input_checksum(dir / "frames");
  ASSERT_TRUE(b.ok());
  EXPECT_NE(*b, *a);
  fs::rename(dir / "frames/f001.obj", dir / "frames/f002.obj");
  EXPECT_NE(*input_checksum(dir / "frames"), *b);
  // A file: its bytes' SHA-256.
  EXPECT_EQ(*input_checksum(dir / "frames/f000.obj"), sha256_hex("v 0 0 0\n"));
  EXPECT_FALSE(input_checksum(dir / "absent.npy").ok());
}

}  // namespace
}  // namespace exvis::batch
