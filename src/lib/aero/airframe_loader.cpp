#include "aero/airframe_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

namespace apflight::aero {

namespace {

struct AirframeEntry {
  const char* name;
  const char* file;
};
constexpr AirframeEntry kAirframes[] = {{"phi_theory", "phi_theory.yaml"},
                                        {"ma_bspline", "ma_bspline.yaml"},
                                        {"lyu_global", "lyu_global.json"}};

void set_error(std::string* error, const std::filesystem::path& file, const std::string& what) {
  if (error) *error = file.string() + ": " + what;
}

bool check_readable(const std::filesystem::path& file, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    set_error(error, file, "file not found (or not a regular file)");
    return false;
  }
  return true;
}

// A YAML sequence of numbers; the message says which entry is wrong.
std::optional<std::vector<double>> yaml_numbers(const YAML::Node& node, const std::string& field,
                                                std::string* why) {
  if (!node) {
    *why = "missing field '" + field + "'";
    return std::nullopt;
  }
  if (!node.IsSequence()) {
    *why = "field '" + field + "' is not a list";
    return std::nullopt;
  }
  std::vector<double> values;
  values.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    double value = 0.0;
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], value)) {
      *why = "field '" + field + "' entry " + std::to_string(i) + " is not a number";
      return std::nullopt;
    }
    if (!std::isfinite(value)) {
      *why = "field '" + field + "' entry " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
    values.push_back(value);
  }
  return values;
}

std::optional<YAML::Node> load_yaml(const std::filesystem::path& file, std::string* error) {
  if (!check_readable(file, error)) return std::nullopt;
  try {
    YAML::Node root = YAML::LoadFile(file.string());
    if (!root.IsMap()) {
      set_error(error, file, "top level is not a mapping");
      return std::nullopt;
    }
    return root;
  } catch (const YAML::Exception& e) {
    set_error(error, file, std::string("YAML parse error: ") + e.what());
    return std::nullopt;
  }
}

std::optional<std::vector<double>> json_numbers(const nlohmann::json& root, const char* field,
                                                std::string* why) {
  const auto it = root.find(field);
  if (it == root.end()) {
    *why = std::string("missing field '") + field + "'";
    return std::nullopt;
  }
  if (!it->is_array()) {
    *why = std::string("field '") + field + "' is not an array";
    return std::nullopt;
  }
  std::vector<double> values;
  values.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) {
    const nlohmann::json& entry = (*it)[i];
    if (!entry.is_number()) {
      *why = std::string("field '") + field + "' entry " + std::to_string(i) + " is not a number";
      return std::nullopt;
    }
    const double value = entry.get<double>();
    if (!std::isfinite(value)) {
      *why = std::string("field '") + field + "' entry " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace

std::vector<std::string> airframe_names() {
  std::vector<std::string> names;
  for (const AirframeEntry& entry : kAirframes) names.emplace_back(entry.name);
  return names;
}

std::string airframe_file_name(std::string_view name) {
  for (const AirframeEntry& entry : kAirframes) {
    if (name == entry.name) return entry.file;
  }
  return {};
}

std::filesystem::path default_airframe_dir() {
  if (const char* dir = std::getenv("APFLIGHT_AIRFRAME_DIR"); dir && *dir) return dir;
  if (const char* src = std::getenv("APFLIGHT_SOURCE_DIR"); src && *src) {
    return std::filesystem::path(src) / "sitl" / "airframes";
  }
  return APFLIGHT_AERO_DEFAULT_AIRFRAME_DIR;
}

std::unique_ptr<PhiTheoryModel> load_phi_theory(const std::filesystem::path& file,
                                                std::string* error) {
  const auto root = load_yaml(file, error);
  if (!root) return nullptr;
  const YAML::Node phi = (*root)["phi"];
  if (!phi || !phi.IsSequence() || phi.size() != 3) {
    set_error(error, file, "field 'phi' must be a 3x3 list of rows");
    return nullptr;
  }
  PhiTheoryParams params;
  for (std::size_t r = 0; r < 3; ++r) {
    std::string why;
    const auto row = yaml_numbers(phi[r], "phi[" + std::to_string(r) + "]", &why);
    if (!row) {
      set_error(error, file, why);
      return nullptr;
    }
    if (row->size() != 3) {
      set_error(error, file,
                "row phi[" + std::to_string(r) + "] has " + std::to_string(row->size()) +
                    " entries, expected 3");
      return nullptr;
    }
    for (std::size_t c = 0; c < 3; ++c) {
      params.phi_n_s2_per_m2(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          (*row)[c];
    }
  }
  std::string why;
  auto model = PhiTheoryModel::create(params, &why);
  if (!model) set_error(error, file, why);
  return model;
}

std::unique_ptr<MaBsplineModel> load_ma_bspline(const std::filesystem::path& file,
                                                std::string* error) {
  const auto root = load_yaml(file, error);
  if (!root) return nullptr;
  MaBsplineParams params;
  std::string why;
  const YAML::Node scale_node = (*root)["scale_factor"];
  if (!scale_node || !scale_node.IsScalar() ||
      !YAML::convert<double>::decode(scale_node, params.scale_factor)) {
    set_error(error, file, "field 'scale_factor' missing or not a number");
    return nullptr;
  }
  const std::pair<const char*, std::vector<double>*> fields[] = {{"cx_knots", &params.cx_knots_rad},
                                                                 {"cx_coefs", &params.cx_coefs},
                                                                 {"cz_knots", &params.cz_knots_rad},
                                                                 {"cz_coefs", &params.cz_coefs}};
  for (const auto& [field, target] : fields) {
    auto values = yaml_numbers((*root)[field], field, &why);
    if (!values) {
      set_error(error, file, why);
      return nullptr;
    }
    *target = std::move(*values);
  }
  auto model = MaBsplineModel::create(params, &why);
  if (!model) set_error(error, file, why);
  return model;
}

std::unique_ptr<LyuGlobalModel> load_lyu_global(const std::filesystem::path& file,
                                                std::string* error,
                                                const LyuGlobalOptions& options) {
  if (!check_readable(file, error)) return nullptr;
  nlohmann::json root;
  try {
    std::ifstream stream(file);
    root = nlohmann::json::parse(stream);
  } catch (const nlohmann::json::exception& e) {
    set_error(error, file, std::string("JSON parse error: ") + e.what());
    return nullptr;
  }
  if (!root.is_object()) {
    set_error(error, file, "top level is not an object");
    return nullptr;
  }
  LyuGlobalParams params;
  const auto rho = root.find("rho");
  if (rho == root.end() || !rho->is_number()) {
    set_error(error, file, "field 'rho' missing or not a number");
    return nullptr;
  }
  params.rho_kg_per_m3 = rho->get<double>();
  const std::pair<const char*, std::vector<double>*> fields[] = {
      {"kCL", &params.k_lift}, {"kCD", &params.k_drag},  {"kCY", &params.k_side},
      {"kCl", &params.k_roll}, {"kCm", &params.k_pitch}, {"kCn", &params.k_yaw}};
  std::string why;
  for (const auto& [field, target] : fields) {
    auto values = json_numbers(root, field, &why);
    if (!values) {
      set_error(error, file, why);
      return nullptr;
    }
    *target = std::move(*values);
  }
  auto model = LyuGlobalModel::create(params, &why, options);
  if (!model) set_error(error, file, why);
  return model;
}

std::unique_ptr<AeroModel> load_airframe(std::string_view name,
                                         const std::filesystem::path& airframe_dir,
                                         std::string* error, const AirframeOptions& options) {
  const std::string file_name = airframe_file_name(name);
  if (file_name.empty()) {
    if (error) {
      *error = "unknown airframe '" + std::string(name) + "' (known:";
      for (const AirframeEntry& entry : kAirframes) *error += std::string(" ") + entry.name;
      *error += ")";
    }
    return nullptr;
  }
  const std::filesystem::path file = airframe_dir / file_name;
  if (name == "lyu_global") return load_lyu_global(file, error, options.lyu);
  std::unique_ptr<AeroModel> base;
  if (name == "phi_theory") base = load_phi_theory(file, error);
  if (name == "ma_bspline") base = load_ma_bspline(file, error);
  if (!base || !options.sideslip) return base;
  std::string why;
  auto model = SideslipAirframe::create(std::move(base), options.sideslip_params, &why);
  if (!model) set_error(error, file, why);
  return model;
}

}  // namespace apflight::aero
