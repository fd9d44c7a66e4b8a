// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Plain-text file format for OcpQp problems (and optionally their solution), so that QPs met in
// flight or simulation can be recorded and replayed in tests and benchmarks. Set-up code only
// (allocates, does I/O).
//
// Format, version 1. Whitespace-separated tokens; '#' starts a comment to the end of the line.
// Every field is a keyword followed by exactly the listed number of values. Matrices are
// row-major. Numbers are decimal (written with 17 significant digits, so a round trip is exact);
// "inf" / "-inf" are allowed in bounds only, "nan" nowhere. soft values are 0 or 1.
//
//   apflight_ocp_qp 1
//   dims <nx> <nu> <N>
//   x0 <nx>
//   stage <k>                      k = 0 .. N-1, in order
//     A <nx*nx>  B <nx*nu>  b <nx>
//     Q <nx*nx>  S <nu*nx>  R <nu*nu>  q <nx>  r <nu>
//     lbx <nx>  ubx <nx>  soft <nx>  zl <nx>  zu <nx>  Zl <nx>  Zu <nx>   (unused at k = 0)
//     lbu <nu>  ubu <nu>
//   stage <N>
//     Q <nx*nx>  q <nx>  lbx <nx>  ubx <nx>  soft <nx>  zl <nx>  zu <nx>  Zl <nx>  Zu <nx>
//   solution <0|1>
//   (if 1:)  for k = 0..N:  x <nx>, then for k < N: u <nu>  pi <nx>, then sl <nx>  su <nx>
//   end
//
// read_ocp_qp checks the header, that dims match the template (nx = NX, nu = NU,
// 1 <= N <= NMAX), every keyword and count, the stage indices, and rejects NaN, infinities
// outside bounds, soft values other than 0/1, truncated input and trailing tokens.
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "qp/ocp_qp.hpp"

namespace apflight::qp {

namespace io_detail {

// Reads whitespace-separated tokens, skipping '#' comments.
class TokenReader {
 public:
  explicit TokenReader(std::istream& in) : in_(in) {}
  bool next(std::string& token);
  int line() const { return line_; }

 private:
  std::istream& in_;
  int line_ = 1;
};

enum class Values { kFinite, kBound, kMask };

// Expects `keyword` and then `count` values; on failure sets *error (if given) and returns false.
bool read_field(TokenReader& reader, const char* keyword, int stage, int count, Values kind,
                std::vector<double>& out, std::string* error);
bool expect_keyword_int(TokenReader& reader, const char* keyword, int& value, std::string* error);
void write_field(std::ostream& os, const char* keyword, const double* values, int count);

template <typename M>
void write_matrix(std::ostream& os, const char* keyword, const M& m) {
  std::vector<double> v;
  v.reserve(static_cast<size_t>(m.size()));
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) v.push_back(static_cast<double>(m(r, c)));
  }
  write_field(os, keyword, v.data(), static_cast<int>(v.size()));
}

template <typename M>
bool read_matrix(TokenReader& reader, const char* keyword, int stage, Values kind, M& m,
                 std::string* error) {
  std::vector<double> v;
  if (!read_field(reader, keyword, stage, static_cast<int>(m.size()), kind, v, error)) {
    return false;
  }
  int i = 0;
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) m(r, c) = static_cast<typename M::Scalar>(v[i++]);
  }
  return true;
}

}  // namespace io_detail

// Writes qp (stages 0..N) and, if sol is not null, the solution.
template <int NX, int NU, int NMAX>
void write_ocp_qp(std::ostream& os, const OcpQp<NX, NU, NMAX>& qp,
                  const OcpQpSolution<NX, NU, NMAX>* sol) {
  using namespace io_detail;
  const int N = qp.N;
  os << "apflight_ocp_qp 1\n";
  os << "dims " << NX << ' ' << NU << ' ' << N << '\n';
  write_matrix(os, "x0", qp.x0);
  const auto write_state_bounds = [&](int k) {
    write_matrix(os, "lbx", qp.lbx[k]);
    write_matrix(os, "ubx", qp.ubx[k]);
    write_matrix(os, "soft", qp.soft_x[k]);
    write_matrix(os, "zl", qp.zl[k]);
    write_matrix(os, "zu", qp.zu[k]);
    write_matrix(os, "Zl", qp.Zl[k]);
    write_matrix(os, "Zu", qp.Zu[k]);
  };
  for (int k = 0; k < N; ++k) {
    os << "stage " << k << '\n';
    write_matrix(os, "A", qp.A[k]);
    write_matrix(os, "B", qp.B[k]);
    write_matrix(os, "b", qp.b[k]);
    write_matrix(os, "Q", qp.Q[k]);
    write_matrix(os, "S", qp.S[k]);
    write_matrix(os, "R", qp.R[k]);
    write_matrix(os, "q", qp.q[k]);
    write_matrix(os, "r", qp.r[k]);
    write_state_bounds(k);
    write_matrix(os, "lbu", qp.lbu[k]);
    write_matrix(os, "ubu", qp.ubu[k]);
  }
  os << "stage " << N << '\n';
  write_matrix(os, "Q", qp.Q[N]);
  write_matrix(os, "q", qp.q[N]);
  write_state_bounds(N);
  os << "solution " << (sol != nullptr ? 1 : 0) << '\n';
  if (sol != nullptr) {
    for (int k = 0; k <= N; ++k) {
      write_matrix(os, "x", sol->x[k]);
      if (k < N) {
        write_matrix(os, "u", sol->u[k]);
        write_matrix(os, "pi", sol->pi[k]);
      }
      write_matrix(os, "sl", sol->sl[k]);
      write_matrix(os, "su", sol->su[k]);
    }
  }
  os << "end\n";
}

// Reads a problem written by write_ocp_qp. On success returns true and sets qp (and *sol if
// sol is not null and the file holds one; *has_solution tells which). On failure returns false,
// sets *error to a message naming the field and line, and leaves qp in an unspecified state.
template <int NX, int NU, int NMAX>
bool read_ocp_qp(std::istream& is, OcpQp<NX, NU, NMAX>& qp, OcpQpSolution<NX, NU, NMAX>* sol,
                 std::string* error, bool* has_solution = nullptr) {
  using namespace io_detail;
  TokenReader rd(is);
  const auto fail = [&](const std::string& msg) {
    if (error != nullptr) *error = msg + " (line " + std::to_string(rd.line()) + ")";
    return false;
  };
  int version = 0;
  if (!expect_keyword_int(rd, "apflight_ocp_qp", version, error)) return false;
  if (version != 1) return fail("unsupported format version " + std::to_string(version));
  std::string tok;
  if (!rd.next(tok) || tok != "dims") return fail("expected 'dims'");
  int nx = 0, nu = 0, n = 0;
  {
    std::vector<double> d;
    if (!read_field(rd, nullptr, -1, 3, Values::kFinite, d, error)) return false;
    nx = static_cast<int>(d[0]);
    nu = static_cast<int>(d[1]);
    n = static_cast<int>(d[2]);
    if (d[0] != nx || d[1] != nu || d[2] != n) return fail("dims must be integers");
  }
  if (nx != NX || nu != NU) {
    return fail("dims " + std::to_string(nx) + "x" + std::to_string(nu) +
                " do not match nx=" + std::to_string(NX) + ", nu=" + std::to_string(NU));
  }
  if (n < 1 || n > NMAX) {
    return fail("horizon N=" + std::to_string(n) + " outside [1, " + std::to_string(NMAX) + "]");
  }
  qp.clear(n);
  if (!read_matrix(rd, "x0", -1, Values::kFinite, qp.x0, error)) return false;
  const auto read_state_bounds = [&](int k) {
    return read_matrix(rd, "lbx", k, Values::kBound, qp.lbx[k], error) &&
           read_matrix(rd, "ubx", k, Values::kBound, qp.ubx[k], error) &&
           read_matrix(rd, "soft", k, Values::kMask, qp.soft_x[k], error) &&
           read_matrix(rd, "zl", k, Values::kFinite, qp.zl[k], error) &&
           read_matrix(rd, "zu", k, Values::kFinite, qp.zu[k], error) &&
           read_matrix(rd, "Zl", k, Values::kFinite, qp.Zl[k], error) &&
           read_matrix(rd, "Zu", k, Values::kFinite, qp.Zu[k], error);
  };
  for (int k = 0; k <= n; ++k) {
    int idx = -1;
    if (!expect_keyword_int(rd, "stage", idx, error)) return false;
    if (idx != k)
      return fail("expected stage " + std::to_string(k) + ", got " + std::to_string(idx));
    if (k < n) {
      const bool ok = read_matrix(rd, "A", k, Values::kFinite, qp.A[k], error) &&
                      read_matrix(rd, "B", k, Values::kFinite, qp.B[k], error) &&
                      read_matrix(rd, "b", k, Values::kFinite, qp.b[k], error) &&
                      read_matrix(rd, "Q", k, Values::kFinite, qp.Q[k], error) &&
                      read_matrix(rd, "S", k, Values::kFinite, qp.S[k], error) &&
                      read_matrix(rd, "R", k, Values::kFinite, qp.R[k], error) &&
                      read_matrix(rd, "q", k, Values::kFinite, qp.q[k], error) &&
                      read_matrix(rd, "r", k, Values::kFinite, qp.r[k], error) &&
                      read_state_bounds(k) &&
                      read_matrix(rd, "lbu", k, Values::kBound, qp.lbu[k], error) &&
                      read_matrix(rd, "ubu", k, Values::kBound, qp.ubu[k], error);
      if (!ok) return false;
    } else {
      const bool ok = read_matrix(rd, "Q", k, Values::kFinite, qp.Q[k], error) &&
                      read_matrix(rd, "q", k, Values::kFinite, qp.q[k], error) &&
                      read_state_bounds(k);
      if (!ok) return false;
    }
  }
  int with_solution = -1;
  if (!expect_keyword_int(rd, "solution", with_solution, error)) return false;
  if (with_solution != 0 && with_solution != 1) return fail("solution flag must be 0 or 1");
  if (with_solution == 1) {
    OcpQpSolution<NX, NU, NMAX> tmp;
    for (int k = 0; k <= n; ++k) {
      bool ok = read_matrix(rd, "x", k, Values::kFinite, tmp.x[k], error);
      if (ok && k < n) {
        ok = read_matrix(rd, "u", k, Values::kFinite, tmp.u[k], error) &&
             read_matrix(rd, "pi", k, Values::kFinite, tmp.pi[k], error);
      }
      ok = ok && read_matrix(rd, "sl", k, Values::kFinite, tmp.sl[k], error) &&
           read_matrix(rd, "su", k, Values::kFinite, tmp.su[k], error);
      if (!ok) return false;
    }
    if (sol != nullptr) *sol = tmp;
  }
  if (!rd.next(tok) || tok != "end") return fail("expected 'end'");
  if (rd.next(tok)) return fail("unexpected token '" + tok + "' after 'end'");
  if (has_solution != nullptr) *has_solution = with_solution == 1;
  return true;
}

}  // namespace apflight::qp
