// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the ULog reader behind apflight-ulog (CSV export for the plots).
// Property: any byte string gives a parsed log or an error message; reading every field of
// every data record of a parsed log (what the CSV export does) stays inside the buffer.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "ulog/ulog_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using apflight::ulog::Reader;
  Reader r;
  std::string error;
  if (!r.parse(data, size, &error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  double sum = 0.0;
  for (const auto& rec : r.data()) {
    const auto sub = r.subscriptions().find(rec.msg_id);
    if (sub == r.subscriptions().end() || sub->second.format == nullptr) continue;
    for (const auto& f : sub->second.format->fields) {
      const int n = f.array_size > 0 ? f.array_size : 1;
      for (int k = 0; k < n; ++k) sum += r.value(rec, f, k);
    }
  }
  volatile double sink = sum;  // keep the reads
  (void)sink;
  return 0;
}
