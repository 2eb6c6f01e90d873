// SHA-256 (FIPS 180-4), for the checksums in an output set's manifest: a
// user can check them with `sha256sum`.
#ifndef INCAL_SHA256_H_
#define INCAL_SHA256_H_

#include <cstddef>
#include <cstdint>
#include <string>

namespace incal {

// Incremental: Update with the pieces, then HexDigest once.
class Sha256 {
 public:
  explicit Sha256(bool portable = false);  // portable: without the x86 SHA extensions
  void Update(const char* data, size_t n);
  void Update(const std::string& s) { Update(s.data(), s.size()); }
  std::string HexDigest();  // lower-case hex; the object is used up

 private:
  using BlockFunction = void (*)(const unsigned char*, uint32_t*);
  static BlockFunction PreferredBlock();
  BlockFunction block_;
  uint32_t h_[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  unsigned char buffer_[64] = {};
  size_t buffered_ = 0;
  uint64_t total_ = 0;
};

// Lower-case hex digest of `data`.
std::string Sha256Hex(const std::string& data);
// Lower-case hex digest of a file's bytes, read in pieces; "" when it
// cannot be read.
std::string FileSha256(const std::string& path);
// The same without the x86 SHA extensions, which Sha256Hex uses where the
// processor has them (tests compare the two).
std::string Sha256HexPortable(const std::string& data);

}  // namespace incal

#endif  // INCAL_SHA256_H_
