// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// PX4 ULog file format writer (https://docs.px4.io/main/en/dev_log/ulog_file_format.html).
//
// Layout: 16-byte header, then the definitions section (flag bits, formats, info,
// parameters) and the data section (add-logged, data, logging strings, dropouts, sync).
// The writer only frames messages; where the bytes go is the Sink's business (a file, or
// the logger's ring buffer). Every message is handed to the sink whole, so a sink that must
// drop (ring full) drops whole messages and the file stays parseable.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace apflight::ulog {

class Sink {
 public:
  // Writes one framed message made of n parts, all or nothing. False: dropped.
  virtual bool write_parts(const void* const* parts, const std::size_t* sizes, int n) = 0;

 protected:
  ~Sink() = default;
};

enum class LogLevel : uint8_t {
  kEmerg = '0',
  kAlert,
  kCrit,
  kErr,
  kWarning,
  kNotice,
  kInfo,
  kDebug
};

class Writer {
 public:
  explicit Writer(Sink* sink) : sink_(sink) {}

  bool header(uint64_t timestamp_us);
  bool flag_bits();  // no compat/incompat flags, no appended data
  // "name:type field;type[N] field;..." (the part after the colon is `fields`)
  bool format(std::string_view name, std::string_view fields);
  bool info(std::string_view key_type_and_name, const void* value,
            std::size_t size);  // e.g. "char[8] sys_name"
  bool info_string(std::string_view name, std::string_view value);
  bool parameter_float(std::string_view name, float value);
  bool parameter_int32(std::string_view name, int32_t value);
  bool add_logged(uint16_t msg_id, uint8_t multi_id, std::string_view message_name);
  bool data(uint16_t msg_id, const void* payload, std::size_t size);
  bool logging(LogLevel level, uint64_t timestamp_us, std::string_view text);
  bool dropout(uint16_t duration_ms);
  bool sync();

  uint64_t bytes_written() const { return bytes_; }
  uint64_t messages_dropped() const { return dropped_; }

 private:
  bool message(uint8_t type, const void* const* parts, const std::size_t* sizes, int n);
  Sink* sink_;
  uint64_t bytes_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace apflight::ulog
