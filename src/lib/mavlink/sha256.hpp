// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SHA-256 (FIPS 180-4), the hash of MAVLink 2 message signing. Incremental, no allocation.
#include <array>
#include <cstddef>
#include <cstdint>

namespace apflight::mavlink {

class Sha256 {
 public:
  using Digest = std::array<uint8_t, 32>;
  Sha256() { reset(); }
  void reset();
  void update(const uint8_t* data, std::size_t length);
  Digest finish();

 private:
  void compress(const uint8_t* block);
  std::array<uint32_t, 8> h_{};
  std::array<uint8_t, 64> block_{};
  std::size_t block_used_ = 0;
  uint64_t total_bytes_ = 0;
};

}  // namespace apflight::mavlink
