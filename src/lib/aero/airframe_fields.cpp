// SPDX-License-Identifier: BSD-3-Clause
#include "aero/airframe_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

namespace apflight::aero {

namespace {

std::string entry_problem(const std::string& key, std::size_t i, const char* what) {
  return "field '" + key + "' entry " + std::to_string(i) + " is " + what;
}

// Records the problem at `line`; the empty value of any field type.
struct Fail {
  template <class T>
  operator std::optional<T>() const {
    return std::nullopt;
  }
};
Fail fail_at(int line, std::string what, FileProblem* problem) {
  *problem = {line, std::move(what)};
  return Fail{};
}

std::optional<std::vector<double>> yaml_numbers(const YAML::Node& node, const std::string& name,
                                                FileProblem* problem) {
  if (!node.IsSequence()) {
    return fail_at(node.Mark().line + 1, "field '" + name + "' is not a list", problem);
  }
  std::vector<double> values;
  values.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    double value = 0.0;
    const int entry_line = node[i].Mark().line + 1;
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], value)) {
      return fail_at(entry_line, entry_problem(name, i, "not a number"), problem);
    }
    if (!std::isfinite(value))
      return fail_at(entry_line, entry_problem(name, i, "not finite"), problem);
    values.push_back(value);
  }
  return values;
}

// JSON numbers are always finite (the grammar has no NaN or infinity).
std::optional<std::vector<double>> json_numbers(const nlohmann::json& node, const std::string& name,
                                                int line, FileProblem* problem) {
  if (!node.is_array()) return fail_at(line, "field '" + name + "' is not an array", problem);
  std::vector<double> values;
  values.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].is_number()) return fail_at(line, entry_problem(name, i, "not a number"), problem);
    values.push_back(node[i].get<double>());
  }
  return values;
}

class YamlFields final : public AirframeFields {
 public:
  explicit YamlFields(YAML::Node map) : map_(std::move(map)) {}

  bool has(const std::string& key) const override { return static_cast<bool>(map_[key]); }
  int line(const std::string& key) const override {
    const YAML::Node node = map_[key];
    return (node ? node.Mark().line : map_.Mark().line) + 1;
  }
  std::optional<double> number(const std::string& key, FileProblem* problem) const override {
    const YAML::Node node = map_[key];
    if (!node) return fail(key, "missing field '" + key + "'", problem);
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
      return fail(key, "field '" + key + "' is not a number", problem);
    }
    if (!std::isfinite(value)) return fail(key, "field '" + key + "' is not finite", problem);
    return value;
  }
  std::optional<std::vector<double>> numbers(const std::string& key,
                                             FileProblem* problem) const override {
    const YAML::Node node = map_[key];
    if (!node) return fail(key, "missing field '" + key + "'", problem);
    return yaml_numbers(node, key, problem);
  }
  std::optional<std::vector<std::vector<double>>> rows(const std::string& key,
                                                       FileProblem* problem) const override {
    const YAML::Node node = map_[key];
    if (!node) return fail(key, "missing field '" + key + "'", problem);
    if (!node.IsSequence()) return fail(key, "field '" + key + "' is not a list", problem);
    std::vector<std::vector<double>> out;
    for (std::size_t r = 0; r < node.size(); ++r) {
      auto row = yaml_numbers(node[r], key + "[" + std::to_string(r) + "]", problem);
      if (!row) return std::nullopt;
      out.push_back(std::move(*row));
    }
    return out;
  }
  std::unique_ptr<AirframeFields> section(const std::string& key,
                                          FileProblem* problem) const override {
    const YAML::Node node = map_[key];
    if (!node || !node.IsMap()) {
      *problem = {line(key), "field '" + key + "' missing or not a mapping"};
      return nullptr;
    }
    return std::make_unique<YamlFields>(node);
  }
  std::vector<std::string> keys() const override {
    std::vector<std::string> out;
    // Scalar() is empty for a non-scalar key (as<> would throw): reported as an unknown field.
    for (const auto& kv : map_) out.push_back(kv.first.Scalar());
    return out;
  }

 private:
  Fail fail(const std::string& key, std::string what, FileProblem* problem) const {
    return fail_at(line(key), std::move(what), problem);
  }
  YAML::Node map_;
};

// nlohmann::json keeps no positions: a field's line is found in the text, searching for its
// quoted key from where the enclosing object starts.
class JsonFields final : public AirframeFields {
 public:
  JsonFields(std::shared_ptr<const std::string> text, nlohmann::json object, std::size_t start)
      : text_(std::move(text)), object_(std::move(object)), start_(start) {}

  bool has(const std::string& key) const override { return object_.contains(key); }
  int line(const std::string& key) const override { return line_at(key_offset(key)); }
  std::optional<double> number(const std::string& key, FileProblem* problem) const override {
    const auto it = object_.find(key);
    if (it == object_.end()) return fail(key, "missing field '" + key + "'", problem);
    if (!it->is_number()) return fail(key, "field '" + key + "' is not a number", problem);
    return it->get<double>();  // JSON numbers are finite
  }
  std::optional<std::vector<double>> numbers(const std::string& key,
                                             FileProblem* problem) const override {
    const auto it = object_.find(key);
    if (it == object_.end()) return fail(key, "missing field '" + key + "'", problem);
    return json_numbers(*it, key, line(key), problem);
  }
  std::optional<std::vector<std::vector<double>>> rows(const std::string& key,
                                                       FileProblem* problem) const override {
    const auto it = object_.find(key);
    if (it == object_.end()) return fail(key, "missing field '" + key + "'", problem);
    if (!it->is_array()) return fail(key, "field '" + key + "' is not an array", problem);
    std::vector<std::vector<double>> out;
    for (std::size_t r = 0; r < it->size(); ++r) {
      auto row = json_numbers((*it)[r], key + "[" + std::to_string(r) + "]", line(key), problem);
      if (!row) return std::nullopt;
      out.push_back(std::move(*row));
    }
    return out;
  }
  std::unique_ptr<AirframeFields> section(const std::string& key,
                                          FileProblem* problem) const override {
    const auto it = object_.find(key);
    if (it == object_.end() || !it->is_object()) {
      *problem = {line(key), "field '" + key + "' missing or not an object"};
      return nullptr;
    }
    return std::make_unique<JsonFields>(text_, *it, key_offset(key));
  }
  std::vector<std::string> keys() const override {
    std::vector<std::pair<std::size_t, std::string>> found;
    for (const auto& item : object_.items()) found.emplace_back(key_offset(item.key()), item.key());
    std::sort(found.begin(), found.end());
    std::vector<std::string> out;
    for (auto& f : found) out.push_back(std::move(f.second));
    return out;
  }

 private:
  std::size_t key_offset(const std::string& key) const {
    const std::size_t at = text_->find("\"" + key + "\"", start_);
    return at == std::string::npos ? start_ : at;
  }
  int line_at(std::size_t offset) const {
    const auto end = text_->begin() + static_cast<std::ptrdiff_t>(std::min(offset, text_->size()));
    return 1 + static_cast<int>(std::count(text_->begin(), end, '\n'));
  }
  Fail fail(const std::string& key, std::string what, FileProblem* problem) const {
    return fail_at(line(key), std::move(what), problem);
  }
  std::shared_ptr<const std::string> text_;
  nlohmann::json object_;
  std::size_t start_;
};

std::unique_ptr<AirframeFields> read_json(std::shared_ptr<const std::string> text,
                                          FileProblem* problem) {
  try {
    nlohmann::json root = nlohmann::json::parse(*text);
    if (!root.is_object()) {
      *problem = {1, "top level is not an object"};
      return nullptr;
    }
    return std::make_unique<JsonFields>(text, std::move(root), 0);
  } catch (const nlohmann::json::parse_error& e) {
    const auto end = text->begin() + static_cast<std::ptrdiff_t>(std::min(e.byte, text->size()));
    *problem = {1 + static_cast<int>(std::count(text->begin(), end, '\n')),
                std::string("JSON parse error: ") + e.what()};
    return nullptr;
  } catch (const nlohmann::json::exception& e) {
    *problem = {1, std::string("JSON parse error: ") + e.what()};
    return nullptr;
  }
}

std::unique_ptr<AirframeFields> read_yaml(const std::string& text, FileProblem* problem) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      *problem = {1, "top level is not a mapping"};
      return nullptr;
    }
    return std::make_unique<YamlFields>(std::move(root));
  } catch (const YAML::Exception& e) {
    *problem = {e.mark.line + 1, std::string("YAML parse error: ") + e.what()};
    return nullptr;
  }
}

}  // namespace

std::string describe(const std::filesystem::path& file, const FileProblem& problem) {
  return file.string() + ":" + std::to_string(problem.line) + ": " + problem.what;
}

std::unique_ptr<AirframeFields> read_airframe_fields(const std::filesystem::path& file,
                                                     FileProblem* problem) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    *problem = {1, "file not found (or not a regular file)"};
    return nullptr;
  }
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (!in) {
    *problem = {1, "cannot read the file"};
    return nullptr;
  }
  auto text = std::make_shared<const std::string>(buffer.str());
  if (file.extension() == ".json") return read_json(std::move(text), problem);
  return read_yaml(*text, problem);
}

}  // namespace apflight::aero
