// SHA-256 (FIPS 180-4) of files and strings: the checksums a stage records
// for the files it writes (common/file_integrity.h).
#pragma once

#include <cstdint>
#include <string>

namespace cocoa
{
  /// Incremental SHA-256: add() bytes in any pieces, then hex() once.
  class Sha256
  {
  public:
    Sha256();
    void
    add(const void *data, std::size_t n);
    /// The digest as 64 lowercase hexadecimal digits (ends the computation).
    std::string
    hex();

  private:
    void
    block(const unsigned char *p);

    std::uint32_t h[8];
    unsigned char buffer[64];
    std::size_t   used  = 0;
    std::uint64_t total = 0; // bytes
  };

  /// SHA-256 of a string, as hex.
  std::string
  sha256_string(const std::string &data);

  /// SHA-256 of a file's bytes, as hex; InputError naming it if unreadable.
  std::string
  sha256_file(const std::string &path);
} // namespace cocoa
