// SPDX-License-Identifier: BSD-3-Clause
// Stores the reference solution (qp/reference_solution.hpp) in recorded QP files: each file is
// read, solved cold to the reference tolerances and rewritten with that solution in place of the
// one it held. A file that does not read or whose solve does not converge is left unchanged.
// Usage: qp_reference FILE.qp...   (exit status 1 if any file failed)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "qp/ocp_qp_io.hpp"
#include "qp/reference_solution.hpp"
#include "qp/riccati_ipm.hpp"

namespace {

// The dimensions of the recorded NMPC problems (src/lib/mpc: 17 error states, 4 inputs).
using Qp = apflight::qp::OcpQp<17, 4, 40>;
using Solution = apflight::qp::OcpQpSolution<17, 4, 40>;
using Ipm = apflight::qp::RiccatiIpm<17, 4, 40>;

bool store_reference(const std::string& path) {
  auto qp = std::make_unique<Qp>();
  auto sol = std::make_unique<Solution>();
  std::string error;
  {
    std::ifstream in(path);
    if (!in || !apflight::qp::read_ocp_qp(in, *qp, sol.get(), &error)) {
      std::fprintf(stderr, "%s: cannot read: %s\n", path.c_str(), error.c_str());
      return false;
    }
  }
  auto ipm = std::make_unique<Ipm>();
  apflight::qp::IpmInfo info;
  const apflight::qp::QpStatus status =
      ipm->solve(*qp, *sol, apflight::qp::reference_settings(), &info);
  if (status != apflight::qp::QpStatus::kSuccess) {
    std::fprintf(stderr, "%s: reference solve failed (%s after %d iterations)\n", path.c_str(),
                 apflight::qp::to_string(status), info.iterations);
    return false;
  }
  // Written next to the file, then renamed over it: an interrupted run leaves the old file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    apflight::qp::write_ocp_qp(out, *qp, sol.get());
    if (!out) {
      std::fprintf(stderr, "%s: cannot write\n", tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot replace: %s\n", path.c_str(), ec.message().c_str());
    return false;
  }
  std::printf(
      "%s: %d iterations, largest complementarity product %.1e, stationarity %.1e, equality "
      "%.1e\n",
      path.c_str(), info.iterations, info.res_complementarity, info.res_stationarity,
      info.res_equality);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE.qp...\n", argv[0]);
    return 2;
  }
  bool ok = true;
  for (int i = 1; i < argc; ++i) ok = store_reference(argv[i]) && ok;
  return ok ? 0 : 1;
}
