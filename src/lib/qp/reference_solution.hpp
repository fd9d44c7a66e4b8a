// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Settings of the reference solution stored in a recorded QP file (bench/data/*.qp): the same
// solver driven far past the flight tolerances, so that a solve at 1e-8 can be checked against
// it (its own error is orders of magnitude below the 1e-7 such a check allows).
#include "qp/riccati_ipm.hpp"

namespace apflight::qp {

inline IpmSettings reference_settings() {
  IpmSettings s;
  s.tol_complementarity = 1e-13;  // largest of t*lam, s*nu
  s.tol_equality = s.tol_inequality = 1e-12;
  // Relative to max(1, |cost gradient|): rounding of the gradient limits it (riccati_ipm.hpp).
  s.tol_stationarity = 1e-11;
  s.max_iterations = 100;
  return s;
}

}  // namespace apflight::qp
