// SHA-256 (FIPS 180-4), for the checksums in an output set's manifest: a
// user can check them with `sha256sum`.
#ifndef INCAL_SHA256_H_
#define INCAL_SHA256_H_

#include <string>

namespace incal {

// Lower-case hex digest of `data`.
std::string Sha256Hex(const std::string& data);
// The same without the x86 SHA extensions, which Sha256Hex uses where the
// processor has them (tests compare the two).
std::string Sha256HexPortable(const std::string& data);

}  // namespace incal

#endif  // INCAL_SHA256_H_
