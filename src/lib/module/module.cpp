#include "module/module.hpp"

#include <cstring>

namespace apflight::module {

Module* find(const char* name) {
  for (int i = 0; i < kModuleCount; ++i) {
    if (std::strcmp(kModules[i].name, name) == 0) return kModules[i].factory();
  }
  return nullptr;
}

}  // namespace apflight::module
