// SPDX-License-Identifier: BSD-3-Clause
#include "qp/ocp_qp_io.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <sstream>

#include "qp/riccati_ipm.hpp"
#include "qp/test/dense_reference.hpp"

namespace apflight::qp {
namespace {

using Qp = OcpQp<4, 2, 6>;
using Sol = OcpQpSolution<4, 2, 6>;

void make_problem(Qp& qp) {
  test::random_problem(qp, 5, 3);
  const double inf = std::numeric_limits<double>::infinity();
  qp.lbu[1] << -0.5, -inf;
  qp.ubu[1] << 0.5, 0.1;
  qp.lbx[2] << -1.0, -inf, -2.0, -inf;
  qp.ubx[2] << 1.0, inf, 1.0 / 3.0, 2.0;
  qp.soft_x[2] << true, false, true, false;
  qp.zl[2] << 1.5, 0, 2, 0;
  qp.Zl[2] << 10, 0, 1e-3, 0;
  qp.zu[2] = qp.zl[2];
  qp.Zu[2] = qp.Zl[2];
}

template <typename T>
void expect_same(const T& a, const T& b) {
  for (size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k] == b[k]) << "k=" << k;
}

TEST(OcpQpIo, RoundTripIsExact) {
  auto qp = std::make_unique<Qp>();
  make_problem(*qp);
  auto sol = std::make_unique<Sol>();
  RiccatiIpm<4, 2, 6> ipm;
  ASSERT_EQ(ipm.solve(*qp, *sol), QpStatus::kSuccess);
  std::stringstream ss;
  write_ocp_qp(ss, *qp, sol.get());
  auto qp2 = std::make_unique<Qp>();
  auto sol2 = std::make_unique<Sol>();
  std::string error;
  bool has_solution = false;
  ASSERT_TRUE(read_ocp_qp(ss, *qp2, sol2.get(), &error, &has_solution)) << error;
  EXPECT_TRUE(has_solution);
  EXPECT_EQ(qp2->N, 5);
  EXPECT_TRUE(qp2->x0 == qp->x0);
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(qp2->A[k] == qp->A[k] && qp2->B[k] == qp->B[k] && qp2->b[k] == qp->b[k]);
    EXPECT_TRUE(qp2->S[k] == qp->S[k] && qp2->R[k] == qp->R[k] && qp2->r[k] == qp->r[k]);
    EXPECT_TRUE(qp2->lbu[k] == qp->lbu[k] && qp2->ubu[k] == qp->ubu[k]);
  }
  for (int k = 0; k <= 5; ++k) {
    EXPECT_TRUE(qp2->Q[k] == qp->Q[k] && qp2->q[k] == qp->q[k]);
    EXPECT_TRUE(qp2->lbx[k] == qp->lbx[k] && qp2->ubx[k] == qp->ubx[k]);
    EXPECT_TRUE(qp2->soft_x[k] == qp->soft_x[k]);
    EXPECT_TRUE(qp2->zl[k] == qp->zl[k] && qp2->zu[k] == qp->zu[k]);
    EXPECT_TRUE(qp2->Zl[k] == qp->Zl[k] && qp2->Zu[k] == qp->Zu[k]);
    EXPECT_TRUE(sol2->x[k] == sol->x[k] && sol2->sl[k] == sol->sl[k] && sol2->su[k] == sol->su[k]);
    if (k < 5) {
      EXPECT_TRUE(sol2->u[k] == sol->u[k] && sol2->pi[k] == sol->pi[k]);
    }
  }
  // And without a solution.
  std::stringstream ss2;
  write_ocp_qp(ss2, *qp, static_cast<const Sol*>(nullptr));
  ASSERT_TRUE(read_ocp_qp(ss2, *qp2, sol2.get(), &error, &has_solution)) << error;
  EXPECT_FALSE(has_solution);
}

std::string written() {
  auto qp = std::make_unique<Qp>();
  make_problem(*qp);
  std::stringstream ss;
  write_ocp_qp(ss, *qp, static_cast<const Sol*>(nullptr));
  return ss.str();
}

bool read_text(const std::string& text, std::string* error) {
  std::istringstream in(text);
  auto qp = std::make_unique<Qp>();
  return read_ocp_qp(in, *qp, static_cast<Sol*>(nullptr), error);
}

TEST(OcpQpIo, CommentsAreIgnored) {
  std::string text = "# recorded problem\n" + written();
  text.insert(text.find("stage 1"), "# a comment line\n");
  std::string error;
  EXPECT_TRUE(read_text(text, &error)) << error;
}

TEST(OcpQpIo, RejectsBadFiles) {
  const std::string good = written();
  std::string error;
  ASSERT_TRUE(read_text(good, &error)) << error;
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    std::string err;
    EXPECT_FALSE(read_text(text, &err));
    EXPECT_NE(err.find(fragment), std::string::npos) << "error was: " << err;
  };
  // wrong dims for this template, and N beyond NMAX
  std::string t = good;
  t.replace(t.find("dims 4 2 5"), 10, "dims 5 2 5");
  expect_error(t, "do not match");
  t = good;
  t.replace(t.find("dims 4 2 5"), 10, "dims 4 2 9");
  expect_error(t, "horizon");
  // truncated
  expect_error(good.substr(0, good.size() / 2), "truncated");
  expect_error(good.substr(0, good.find("end")), "expected 'end'");
  // NaN in data, infinity outside bounds
  t = good;
  const size_t a = t.find("\nA ") + 3;
  t.replace(a, t.find(' ', a) - a, "nan");
  expect_error(t, "field 'A' of stage 0");
  t = good;
  const size_t q = t.find("\nq ") + 3;
  t.replace(q, t.find(' ', q) - q, "inf");
  expect_error(t, "non-finite value in field 'q'");
  // bad soft mask, wrong keyword order, garbage number, trailing tokens, bad version
  t = good;
  const size_t s = t.find("\nsoft ") + 6;
  t.replace(s, 1, "2");
  expect_error(t, "soft mask");
  t = good;
  t.replace(t.find("\nB "), 3, "\nX ");
  expect_error(t, "expected field 'B'");
  t = good;
  const size_t b = t.find("\nb ") + 3;
  t.replace(b, t.find(' ', b) - b, "1.0x");
  expect_error(t, "bad number");
  expect_error(good + "extra\n", "after 'end'");
  t = good;
  t.replace(0, 17, "apflight_ocp_qp 2");
  expect_error(t, "version");
}

}  // namespace
}  // namespace apflight::qp
