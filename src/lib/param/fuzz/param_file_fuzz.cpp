// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the board parameter file loader (YAML NAME: value).
// Properties: all-or-nothing (a rejected file changes no parameter and says why; an accepted
// one leaves every parameter finite and within its declared range).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "param/param.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace apflight::param;
  reset_all_to_defaults();
  std::array<double, kParamCount> before{};
  for (int i = 0; i < kParamCount; ++i) before[i] = get(static_cast<Id>(i));
  std::string error;
  const bool ok =
      load_string(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &error);
  for (int i = 0; i < kParamCount; ++i) {
    const Id id = static_cast<Id>(i);
    const double v = get(id);
    if (!ok && v != before[i]) std::abort();  // all-or-nothing
    const Def* d = definition(id);
    if (!std::isfinite(v) || v < d->min || v > d->max) std::abort();
  }
  if (!ok && error.empty()) std::abort();
  return 0;
}
