// SHA-256 (what manifests and records vouch with): known answers, and the
// x86 extensions against the portable code.
#include <string>

#include <gtest/gtest.h>

#include "base/sha256.h"

namespace incal {
namespace {

TEST(Sha256, KnownAnswers) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Sha256Hex uses the x86 SHA extensions where present: on every length
// around the block and padding boundaries it must equal the portable code.
TEST(Sha256, ExtensionsAgreeWithThePortableCode) {
  std::string data;
  unsigned x = 12345;
  for (size_t n = 0; n < 600; ++n) {
    EXPECT_EQ(Sha256Hex(data), Sha256HexPortable(data)) << n;
    x = x * 1103515245u + 12345u;
    data += static_cast<char>(x >> 16);
  }
  // Fed in pieces of every size, the incremental hash is the same.
  for (size_t piece : {1, 3, 63, 64, 65, 200}) {
    Sha256 h;
    for (size_t i = 0; i < data.size(); i += piece) h.Update(data.substr(i, piece));
    EXPECT_EQ(h.HexDigest(), Sha256Hex(data)) << piece;
  }
  EXPECT_EQ(Sha256HexPortable(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace
}  // namespace incal
