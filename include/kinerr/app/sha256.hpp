#pragma once
// SHA-256 (FIPS 180-4), for the manifests that mark a run's outputs as whole
// (app/output_set.hpp). Incremental, so that large files are hashed in pieces.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace kinerr {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  /// The digest as 64 lowercase hexadecimal digits; the object is spent afterwards.
  std::string hex_digest();

 private:
  void compress(const unsigned char* block);
  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes seen
};

/// SHA-256 of `bytes` as 64 lowercase hexadecimal digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace kinerr
