#pragma once
// SHA-256 (FIPS 180-4) by OpenSSL's libcrypto: the checksum a run's manifest gives each file.

#include <string>
#include <string_view>

namespace hydroservo {

/// A SHA-256 digest fed piece by piece.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void Update(std::string_view bytes);
  /// The digest of everything fed, as 64 lowercase hex digits; the digest starts over.
  std::string Hex();
  /// The digest of everything fed so far, which goes on.
  std::string HexSoFar() const;

 private:
  void* context_;  // EVP_MD_CTX, kept out of the header
};

}  // namespace hydroservo
