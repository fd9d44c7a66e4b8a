// SPDX-License-Identifier: BSD-3-Clause
// BM_QpSolve: the Riccati IPM on the synthetic NMPC-sized QP (NX = 18, NU = 4, N = 20).
// BM_QpSolveFile: every recorded problem in src/lib/qp/bench/data/*.qp (the NMPC's QPs: NX = 17,
// NU = 4, NMAX = 40; see docs/performance.md for where they come from), solved one per benchmark
// iteration in turn (cold start). us_per_iteration = time per IPM iteration; iterations_<file> =
// IPM iterations of that file; max_u0_error = the largest |u_0 - u_0,ref|_inf over all solves,
// against the reference solution stored in each file (tools/qp_reference.cpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "qp/bench/mpc_like_problem.hpp"
#include "qp/ocp_qp_io.hpp"
#include "qp/riccati_ipm.hpp"

namespace {

using apflight::qp::QpStatus;
using apflight::qp::RiccatiIpm;
using apflight::qp::bench::kMpcN;
using apflight::qp::bench::kMpcNu;
using apflight::qp::bench::kMpcNx;
using MpcQp = apflight::qp::bench::MpcQp;
using MpcSol = apflight::qp::OcpQpSolution<kMpcNx, kMpcNu, kMpcN>;
using MpcIpm = RiccatiIpm<kMpcNx, kMpcNu, kMpcN>;
// Dimensions of the recorded NMPC problems (src/lib/mpc: 17 error states, 4 inputs, 40 stages).
using FileQp = apflight::qp::OcpQp<17, 4, 40>;
using FileSol = apflight::qp::OcpQpSolution<17, 4, 40>;
using FileIpm = RiccatiIpm<17, 4, 40>;

void BM_QpSolve(benchmark::State& state) {
  auto qp = std::make_unique<MpcQp>();
  auto sol = std::make_unique<MpcSol>();
  auto ipm = std::make_unique<MpcIpm>();
  apflight::qp::bench::make_mpc_like_problem(*qp);
  apflight::qp::IpmInfo info;
  QpStatus status = QpStatus::kSuccess;
  for (auto _ : state) {
    status = ipm->solve(*qp, *sol, {}, &info);
    benchmark::DoNotOptimize(sol->u[0].data());
  }
  if (status != QpStatus::kSuccess) state.SkipWithError(apflight::qp::to_string(status));
  state.counters["iterations"] = info.iterations;
  state.counters["inequalities"] = ipm->num_inequalities();
}
BENCHMARK(BM_QpSolve)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

std::string data_dir() {
  return std::string(APFLIGHT_QP_BENCH_DATA_DIR);
}

void BM_QpSolveFile(benchmark::State& state) {
  std::vector<std::unique_ptr<FileQp>> problems;
  std::vector<std::unique_ptr<FileSol>> references;
  std::vector<std::string> names;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir(), ec)) {
    if (entry.path().extension() == ".qp") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    auto qp = std::make_unique<FileQp>();
    auto ref = std::make_unique<FileSol>();
    std::string error;
    bool has_reference = false;
    if (!apflight::qp::read_ocp_qp(in, *qp, ref.get(), &error, &has_reference)) {
      state.SkipWithError(("cannot read " + f.string() + ": " + error).c_str());
      return;
    }
    if (!has_reference) {
      state.SkipWithError((f.string() + " holds no reference solution").c_str());
      return;
    }
    problems.push_back(std::move(qp));
    references.push_back(std::move(ref));
    names.push_back(f.stem().string());
  }
  if (problems.empty()) {
    state.SkipWithError(("no *.qp files in " + data_dir()).c_str());
    return;
  }
  auto sol = std::make_unique<FileSol>();
  auto ipm = std::make_unique<FileIpm>();
  size_t i = 0;
  int failures = 0;
  apflight::qp::IpmInfo info;
  double iterations = 0.0;
  double max_u0_error = 0.0;
  std::vector<int> file_iterations(problems.size(), 0);
  for (auto _ : state) {
    const QpStatus s = ipm->solve(*problems[i], *sol, {}, &info);
    failures += s != QpStatus::kSuccess ? 1 : 0;
    iterations += info.iterations;
    file_iterations[i] = info.iterations;
    max_u0_error = std::max(max_u0_error, (sol->u[0] - references[i]->u[0]).cwiseAbs().maxCoeff());
    i = (i + 1) % problems.size();
    benchmark::DoNotOptimize(sol->u[0].data());
  }
  state.counters["problems"] = static_cast<double>(problems.size());
  state.counters["failures"] = failures;
  state.counters["max_u0_error"] = max_u0_error;
  for (size_t k = 0; k < names.size(); ++k) {
    state.counters["iterations_" + names[k]] = file_iterations[k];
  }
  state.counters["mean_iterations"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  // Seconds per IPM iteration (kIsRate inverted: total time / total iterations), shown in us.
  state.counters["us_per_iteration"] = benchmark::Counter(
      iterations * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_QpSolveFile)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
