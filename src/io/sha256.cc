#include "io/sha256.h"

#include <openssl/evp.h>

#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

EVP_MD_CTX* Context(void* p) { return static_cast<EVP_MD_CTX*>(p); }

void Start(void* p) {
  if (EVP_DigestInit_ex(Context(p), EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256: OpenSSL cannot start a digest");
}

}  // namespace

Sha256::Sha256() : context_(EVP_MD_CTX_new()) {
  if (!context_) throw std::bad_alloc();
  Start(context_);
}

Sha256::~Sha256() { EVP_MD_CTX_free(Context(context_)); }

void Sha256::Update(std::string_view bytes) {
  if (EVP_DigestUpdate(Context(context_), bytes.data(), bytes.size()) != 1)
    throw std::runtime_error("SHA-256: OpenSSL cannot digest");
}

std::string Sha256::Hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(Context(context_), digest, &size) != 1)
    throw std::runtime_error("SHA-256: OpenSSL cannot finish a digest");
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += fmt::format("{:02x}", digest[i]);
  Start(context_);
  return hex;
}

std::string Sha256::HexSoFar() const {
  Sha256 copy;
  if (EVP_MD_CTX_copy_ex(Context(copy.context_), Context(context_)) != 1)
    throw std::runtime_error("SHA-256: OpenSSL cannot copy a digest");
  return copy.Hex();
}

}  // namespace hydroservo
