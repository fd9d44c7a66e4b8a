// SPDX-License-Identifier: BSD-3-Clause
#include "ulog/ulog_writer.hpp"

#include <cstdio>
#include <cstring>

namespace apflight::ulog {

namespace {
constexpr std::size_t kMaxMessage = 0xFFFF;
}

bool Writer::message(uint8_t type, const void* const* parts, const std::size_t* sizes, int n) {
  std::size_t payload = 0;
  for (int i = 0; i < n; ++i) payload += sizes[i];
  if (payload > kMaxMessage || n > 6) {
    ++dropped_;
    return false;
  }
  uint8_t hdr[3];
  const uint16_t size16 = static_cast<uint16_t>(payload);
  std::memcpy(hdr, &size16, 2);  // little-endian on every target we build for
  hdr[2] = type;
  const void* all_parts[7];
  std::size_t all_sizes[7];
  all_parts[0] = hdr;
  all_sizes[0] = sizeof(hdr);
  for (int i = 0; i < n; ++i) {
    all_parts[i + 1] = parts[i];
    all_sizes[i + 1] = sizes[i];
  }
  if (!sink_->write_parts(all_parts, all_sizes, n + 1)) {
    ++dropped_;
    return false;
  }
  bytes_ += sizeof(hdr) + payload;
  return true;
}

bool Writer::header(uint64_t timestamp_us) {
  uint8_t h[16] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 0x01};
  std::memcpy(h + 8, &timestamp_us, 8);
  const void* parts[] = {h};
  const std::size_t sizes[] = {sizeof(h)};
  if (!sink_->write_parts(parts, sizes, 1)) return false;
  bytes_ += sizeof(h);
  return true;
}

bool Writer::flag_bits() {
  uint8_t b[40] = {};
  const void* parts[] = {b};
  const std::size_t sizes[] = {sizeof(b)};
  return message('B', parts, sizes, 1);
}

bool Writer::format(std::string_view name, std::string_view fields) {
  const char colon = ':';
  const void* parts[] = {name.data(), &colon, fields.data()};
  const std::size_t sizes[] = {name.size(), 1, fields.size()};
  return message('F', parts, sizes, 3);
}

bool Writer::info(std::string_view key, const void* value, std::size_t size) {
  if (key.size() > 255) return false;
  const uint8_t key_len = static_cast<uint8_t>(key.size());
  const void* parts[] = {&key_len, key.data(), value};
  const std::size_t sizes[] = {1, key.size(), size};
  return message('I', parts, sizes, 3);
}

bool Writer::info_string(std::string_view name, std::string_view value) {
  char key[256];
  const int n = std::snprintf(key, sizeof(key), "char[%zu] %.*s", value.size(),
                              static_cast<int>(name.size()), name.data());
  if (n <= 0 || n >= static_cast<int>(sizeof(key))) return false;
  return info(std::string_view(key, static_cast<std::size_t>(n)), value.data(), value.size());
}

bool Writer::parameter_float(std::string_view name, float value) {
  char key[128];
  const int n =
      std::snprintf(key, sizeof(key), "float %.*s", static_cast<int>(name.size()), name.data());
  if (n <= 0 || n >= static_cast<int>(sizeof(key))) return false;
  const uint8_t key_len = static_cast<uint8_t>(n);
  const void* parts[] = {&key_len, key, &value};
  const std::size_t sizes[] = {1, static_cast<std::size_t>(n), sizeof(value)};
  return message('P', parts, sizes, 3);
}

bool Writer::parameter_int32(std::string_view name, int32_t value) {
  char key[128];
  const int n =
      std::snprintf(key, sizeof(key), "int32_t %.*s", static_cast<int>(name.size()), name.data());
  if (n <= 0 || n >= static_cast<int>(sizeof(key))) return false;
  const uint8_t key_len = static_cast<uint8_t>(n);
  const void* parts[] = {&key_len, key, &value};
  const std::size_t sizes[] = {1, static_cast<std::size_t>(n), sizeof(value)};
  return message('P', parts, sizes, 3);
}

bool Writer::add_logged(uint16_t msg_id, uint8_t multi_id, std::string_view message_name) {
  const void* parts[] = {&multi_id, &msg_id, message_name.data()};
  const std::size_t sizes[] = {1, 2, message_name.size()};
  return message('A', parts, sizes, 3);
}

bool Writer::data(uint16_t msg_id, const void* payload, std::size_t size) {
  const void* parts[] = {&msg_id, payload};
  const std::size_t sizes[] = {2, size};
  return message('D', parts, sizes, 2);
}

bool Writer::logging(LogLevel level, uint64_t timestamp_us, std::string_view text) {
  const uint8_t lvl = static_cast<uint8_t>(level);
  const void* parts[] = {&lvl, &timestamp_us, text.data()};
  const std::size_t sizes[] = {1, 8, text.size()};
  return message('L', parts, sizes, 3);
}

bool Writer::dropout(uint16_t duration_ms) {
  const void* parts[] = {&duration_ms};
  const std::size_t sizes[] = {2};
  return message('O', parts, sizes, 1);
}

bool Writer::sync() {
  static constexpr uint8_t kMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
  const void* parts[] = {kMagic};
  const std::size_t sizes[] = {8};
  return message('S', parts, sizes, 1);
}

}  // namespace apflight::ulog
