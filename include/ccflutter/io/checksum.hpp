#pragma once
// SHA-256 (OpenSSL EVP) of bytes and of a case's content, for corruption checks of cache entries.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io {

/// Lower-case hex SHA-256 of `bytes` (64 characters).
std::string sha256_hex(std::string_view bytes);

/// Incremental SHA-256, for data read in blocks.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t n);
  /// Lower-case hex digest of everything so far (once).
  std::string hex();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// SHA-256 of every field of `c` in a canonical little-endian serialisation (doubles by their
/// bits), independent of how the case is stored.
std::string case_checksum(const ResultCase& c);

}  // namespace ccflutter::io
