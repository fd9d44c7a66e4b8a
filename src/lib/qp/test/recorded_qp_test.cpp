// SPDX-License-Identifier: BSD-3-Clause
// The recorded NMPC QPs of bench/data against the reference solutions stored in them
// (tools/qp_reference.cpp): the solver at its default tolerances must land on the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "qp/ocp_qp_io.hpp"
#include "qp/reference_solution.hpp"
#include "qp/riccati_ipm.hpp"

namespace apflight::qp {
namespace {

using Qp = OcpQp<17, 4, 40>;
using Sol = OcpQpSolution<17, 4, 40>;
using Ipm = RiccatiIpm<17, 4, 40>;

struct Recorded {
  std::string name;
  std::unique_ptr<Qp> qp = std::make_unique<Qp>();
  std::unique_ptr<Sol> reference = std::make_unique<Sol>();
};

std::vector<Recorded> load_recorded() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(APFLIGHT_QP_DATA_DIR)) {
    if (e.path().extension() == ".qp") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Recorded> out;
  for (const auto& f : files) {
    Recorded r;
    r.name = f.filename().string();
    std::ifstream in(f);
    std::string error;
    bool has_solution = false;
    EXPECT_TRUE(read_ocp_qp(in, *r.qp, r.reference.get(), &error, &has_solution))
        << r.name << ": " << error;
    EXPECT_TRUE(has_solution) << r.name << " holds no reference solution";
    out.push_back(std::move(r));
  }
  return out;
}

double max_u0_error(const Sol& a, const Sol& b) {
  return (a.u[0] - b.u[0]).cwiseAbs().maxCoeff();
}

class RecordedQp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { recorded_ = new std::vector<Recorded>(load_recorded()); }
  static void TearDownTestSuite() { delete recorded_; }
  static std::vector<Recorded>* recorded_;
  std::unique_ptr<Ipm> ipm_ = std::make_unique<Ipm>();
  std::unique_ptr<Sol> sol_ = std::make_unique<Sol>();
  IpmInfo info_;
};
std::vector<Recorded>* RecordedQp::recorded_ = nullptr;

// The stored solution is the reference of this solver (not, say, the flight solve that was
// recorded with the problem): re-solving to the reference tolerances reproduces it.
TEST_F(RecordedQp, StoredSolutionIsTheReference) {
  ASSERT_GE(recorded_->size(), 6u);
  for (const Recorded& r : *recorded_) {
    ASSERT_EQ(ipm_->solve(*r.qp, *sol_, reference_settings(), &info_), QpStatus::kSuccess)
        << r.name;
    EXPECT_LE(info_.res_complementarity, 1e-13) << r.name;  // the largest product
    // Rounding differs between compilers and flags (FMA): 6e-11 seen on the gust QP.
    EXPECT_LE(max_u0_error(*sol_, *r.reference), 1e-9) << r.name;
  }
}

// Default tolerances (1e-8), cold start: u_0 within the solver's target 1e-7 of the reference.
// The termination rule bounds every complementarity product (bounding only their mean left
// u_0 of the gust QP 6e-6 away: one inactive bound kept a multiplier of ~m * 1e-8 / t).
TEST_F(RecordedQp, DefaultSolveMatchesReference) {
  ASSERT_GE(recorded_->size(), 6u);
  for (const Recorded& r : *recorded_) {
    ASSERT_EQ(ipm_->solve(*r.qp, *sol_, {}, &info_), QpStatus::kSuccess) << r.name;
    EXPECT_LE(max_u0_error(*sol_, *r.reference), 1e-7) << r.name;
  }
}

}  // namespace
}  // namespace apflight::qp
