// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Modules: thin layers that wire a library to topics and a work queue (PX4's ModuleBase,
// without its heap). Each module folder defines one class and registers it with
// APFLIGHT_MODULE(name, Class); the board's Kconfig decides which are linked, and the
// generated table lists them. Instances live in static storage.
#include <cstdio>
#include <cstring>

namespace apflight::module {

struct StartContext {
  const char* output_dir = ".";  // where modules that write files (logger) put them
  bool lockstep = false;         // SITL lockstep: deterministic, synchronous I/O
  // Aerodynamic model file of the airframe (aero library format), for the prior-based baseline
  // controllers that may know it; nullptr or "" when none is given.
  const char* airframe_model_file = nullptr;
  // Serial device of the MAVLink link (a telemetry radio); nullptr or "": none.
  const char* mavlink_serial_device = nullptr;
  // The HITL link (a serial device or udp:HOST:PORT) the board's sensors and motors are on
  // (hitl module); nullptr or "": none.
  const char* hitl_device = nullptr;
};

class Module {
 public:
  virtual ~Module() = default;
  virtual const char* name() const = 0;
  // Subscribes, schedules its work items. False (with a message on stderr) if it cannot run.
  virtual bool start(const StartContext& ctx) = 0;
  virtual void stop() {}
  virtual void print_status(std::FILE* out) const { std::fprintf(out, "%s: running\n", name()); }
};

using Factory = Module* (*)();
struct Registration {
  const char* name;
  Factory factory;
};

// The board's modules (generated from the Kconfig selection).
extern const Registration kModules[];
extern const int kModuleCount;

// The module of that name on this board, or nullptr.
inline Module* find(const char* name) {
  for (int i = 0; i < kModuleCount; ++i) {
    if (std::strcmp(kModules[i].name, name) == 0) return kModules[i].factory();
  }
  return nullptr;
}

}  // namespace apflight::module

#define APFLIGHT_MODULE(module_name, Class)                           \
  apflight::module::Module* apflight_module_factory_##module_name() { \
    static Class instance;                                            \
    return &instance;                                                 \
  }
