// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reading the fields of an airframe file (YAML or JSON) with the line each one is on, so that
// every problem is reported as "<file>:<line>: <what>" (set-up code: allocates, never throws).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace apflight::aero {

// A problem found in a file: the line it is on (1-based) and what is wrong.
struct FileProblem {
  int line = 1;
  std::string what;
};

// "<file>:<line>: <what>".
std::string describe(const std::filesystem::path& file, const FileProblem& problem);

// The fields of one mapping (YAML) or object (JSON) of an airframe file.
class AirframeFields {
 public:
  virtual ~AirframeFields() = default;
  virtual bool has(const std::string& key) const = 0;
  // Line of the field (of the mapping itself when the field is missing).
  virtual int line(const std::string& key) const = 0;
  // A finite number; nullopt and *problem if missing, not a number or not finite.
  virtual std::optional<double> number(const std::string& key, FileProblem* problem) const = 0;
  // A list of finite numbers; the problem names the entry that is wrong.
  virtual std::optional<std::vector<double>> numbers(const std::string& key,
                                                     FileProblem* problem) const = 0;
  // A list of lists of finite numbers (a matrix by rows, each row checked as numbers() does,
  // named key[i]).
  virtual std::optional<std::vector<std::vector<double>>> rows(const std::string& key,
                                                               FileProblem* problem) const = 0;
  // The nested mapping under key; nullptr and *problem if it is missing or not a mapping.
  virtual std::unique_ptr<AirframeFields> section(const std::string& key,
                                                  FileProblem* problem) const = 0;
  // The top-level keys, in file order.
  virtual std::vector<std::string> keys() const = 0;
};

// The top level of a YAML (.yaml, .yml) or JSON (.json) file; nullptr and *problem when the
// file is missing, unreadable, malformed or its top level is not a mapping.
std::unique_ptr<AirframeFields> read_airframe_fields(const std::filesystem::path& file,
                                                     FileProblem* problem);

}  // namespace apflight::aero
