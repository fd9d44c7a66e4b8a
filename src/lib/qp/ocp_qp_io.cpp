// SPDX-License-Identifier: BSD-3-Clause
#include "qp/ocp_qp_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace apflight::qp::io_detail {

bool TokenReader::next(std::string& token) {
  token.clear();
  int c = 0;
  while ((c = in_.get()) != EOF) {
    if (c == '#') {
      while ((c = in_.get()) != EOF && c != '\n') {
      }
      if (c == EOF) break;
    }
    if (c == '\n') {
      if (!token.empty()) {
        in_.unget();  // count the newline on the next call
        return true;
      }
      ++line_;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      if (!token.empty()) return true;
      continue;
    }
    token.push_back(static_cast<char>(c));
  }
  return !token.empty();
}

namespace {

std::string where(const char* keyword, int stage, int index) {
  std::string s = keyword != nullptr ? std::string("field '") + keyword + "'" : "dims";
  if (stage >= 0) s += " of stage " + std::to_string(stage);
  if (index >= 0) s += ", value " + std::to_string(index);
  return s;
}

bool set_error(std::string* error, const std::string& msg, const TokenReader& rd) {
  if (error != nullptr) *error = msg + " (line " + std::to_string(rd.line()) + ")";
  return false;
}

// Full-token decimal parse; accepts "inf", "-inf", "+inf" (any case) and rejects NaN.
bool parse_number(const std::string& tok, double& out) {
  if (tok.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end != tok.c_str() + tok.size()) return false;
  if (std::isnan(v)) return false;
  if (errno == ERANGE && std::isinf(v)) return false;  // overflowing literal, not "inf"
  out = v;
  return true;
}

}  // namespace

bool read_field(TokenReader& reader, const char* keyword, int stage, int count, Values kind,
                std::vector<double>& out, std::string* error) {
  std::string tok;
  if (keyword != nullptr) {
    if (!reader.next(tok)) {
      return set_error(error, "truncated input: expected " + where(keyword, stage, -1), reader);
    }
    if (tok != keyword) {
      return set_error(error, "expected " + where(keyword, stage, -1) + ", got '" + tok + "'",
                       reader);
    }
  }
  out.assign(static_cast<size_t>(count), 0.0);
  for (int i = 0; i < count; ++i) {
    if (!reader.next(tok)) {
      return set_error(error, "truncated input in " + where(keyword, stage, i), reader);
    }
    double v = 0.0;
    if (!parse_number(tok, v)) {
      return set_error(error, "bad number '" + tok + "' in " + where(keyword, stage, i), reader);
    }
    if (kind != Values::kBound && !std::isfinite(v)) {
      return set_error(error, "non-finite value in " + where(keyword, stage, i), reader);
    }
    if (kind == Values::kMask && v != 0.0 && v != 1.0) {
      return set_error(error, "soft mask must be 0 or 1 in " + where(keyword, stage, i), reader);
    }
    out[static_cast<size_t>(i)] = v;
  }
  return true;
}

bool expect_keyword_int(TokenReader& reader, const char* keyword, int& value, std::string* error) {
  std::string tok;
  if (!reader.next(tok)) {
    return set_error(error, std::string("truncated input: expected '") + keyword + "'", reader);
  }
  if (tok != keyword) {
    return set_error(error, std::string("expected '") + keyword + "', got '" + tok + "'", reader);
  }
  if (!reader.next(tok)) {
    return set_error(error, std::string("truncated input after '") + keyword + "'", reader);
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(tok.c_str(), &end, 10);
  if (tok.empty() || end != tok.c_str() + tok.size() || errno != 0 || v < -1000000 || v > 1000000) {
    return set_error(error, std::string("expected an integer after '") + keyword + "'", reader);
  }
  value = static_cast<int>(v);
  return true;
}

void write_field(std::ostream& os, const char* keyword, const double* values, int count) {
  os << keyword;
  char buf[32];
  for (int i = 0; i < count; ++i) {
    const double v = values[i];
    if (std::isinf(v)) {
      os << (v > 0 ? " inf" : " -inf");
    } else {
      std::snprintf(buf, sizeof(buf), " %.17g", v);
      os << buf;
    }
  }
  os << '\n';
}

}  // namespace apflight::qp::io_detail
