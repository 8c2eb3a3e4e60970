#include "io/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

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

std::string Sha256OfFile(const std::filesystem::path& path, long long& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(
        fmt::format("{}: cannot open ({})", path.string(), std::strerror(errno)));
  Sha256 sha;
  std::vector<char> block(std::size_t{1} << 16);
  bytes = 0;
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    sha.Update({block.data(), static_cast<std::size_t>(in.gcount())});
    bytes += in.gcount();
  }
  if (in.bad()) throw std::runtime_error(fmt::format("{}: cannot read the file", path.string()));
  return sha.Hex();
}

}  // namespace hydroservo
