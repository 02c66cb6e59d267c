// SHA-256 against the FIPS 180-4 / NIST test vectors.
#include "base/sha256.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis {
namespace {

TEST(Sha256, NistVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalEqualsOneShotAndFile) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += std::to_string(i * 7919) + ",";
  Sha256 h;
  for (size_t i = 0; i < text.size(); i += 37) h.update(text.substr(i, 37));
  const std::string one_shot = sha256_hex(text);
  EXPECT_EQ(h.hex_digest(), one_shot);
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "t.txt", text).ok());
  StatusOr<std::string> file = sha256_file(dir / "t.txt");
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(*file, one_shot);
  EXPECT_FALSE(sha256_file(dir / "missing").ok());
}

}  // namespace
}  // namespace exvis
