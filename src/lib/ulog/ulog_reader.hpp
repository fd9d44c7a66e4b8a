// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// ULog reader: parses a whole file held in memory. Used by the tests, the CSV exporter that
// feeds the plots, and fuzzed: any byte string gives either a parsed log or a clear error.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace apflight::ulog {

struct Field {
  std::string type;  // primitive ULog type (uint8_t ... double, bool, char)
  std::string name;
  int array_size = 0;  // 0: scalar
  std::size_t offset = 0;
  std::size_t elem_size = 0;
};

struct Format {
  std::string name;
  std::vector<Field> fields;
  std::size_t size = 0;  // bytes of one sample
  int field_index(const std::string& name) const;
};

struct Subscription {
  std::string message_name;
  uint8_t multi_id = 0;
  const Format* format = nullptr;
};

struct DataRecord {
  uint16_t msg_id;
  std::size_t offset;  // payload offset in the file buffer (after msg_id)
  std::size_t size;
};

struct LogString {
  uint8_t level;
  uint64_t timestamp_us;
  std::string text;
};

class Reader {
 public:
  bool parse(const uint8_t* data, std::size_t size, std::string* error);

  uint64_t start_timestamp_us() const { return start_us_; }
  const std::map<std::string, Format>& formats() const { return formats_; }
  const std::map<std::string, std::string>& info() const { return info_; }  // key name -> raw bytes
  const std::map<std::string, double>& parameters() const { return params_; }
  const std::map<uint16_t, Subscription>& subscriptions() const { return subs_; }
  const std::vector<DataRecord>& data() const { return data_; }
  const std::vector<LogString>& log_strings() const { return logs_; }
  uint32_t dropouts() const { return dropouts_; }

  // Value of field f (element k) of a data record, converted to double.
  double value(const DataRecord& r, const Field& f, int k = 0) const;

 private:
  const uint8_t* buf_ = nullptr;
  std::size_t size_ = 0;
  uint64_t start_us_ = 0;
  std::map<std::string, Format> formats_;
  std::map<std::string, std::string> info_;
  std::map<std::string, double> params_;
  std::map<uint16_t, Subscription> subs_;
  std::vector<DataRecord> data_;
  std::vector<LogString> logs_;
  uint32_t dropouts_ = 0;
};

}  // namespace apflight::ulog
