// SPDX-License-Identifier: BSD-3-Clause
#include "aero/airframe_loader.hpp"

#include <algorithm>
#include <cstdlib>

#include "aero/airframe_fields.hpp"

namespace apflight::aero {

namespace {

namespace fs = std::filesystem;

struct AirframeEntry {
  const char* name;
  const char* file;
};
constexpr AirframeEntry kAirframes[] = {{"phi_theory", "phi_theory.yaml"},
                                        {"ma_bspline", "ma_bspline.yaml"},
                                        {"lyu_global", "lyu_global.json"}};

void set_error(std::string* error, const fs::path& file, const FileProblem& problem) {
  if (error) *error = describe(file, problem);
}

// A model's own check names the field first ("cx: ...", "kCn has ..."): the problem goes on
// that field's line (a spline's knots when the name is a spline's).
FileProblem model_problem(const AirframeFields& fields, const std::string& why) {
  const std::string name = why.substr(0, why.find_first_of(": ["));
  for (const std::string& key : {name, name + "_knots"}) {
    if (fields.has(key)) return {fields.line(key), why};
  }
  return {1, why};
}

std::unique_ptr<PhiTheoryModel> phi_from(const AirframeFields& fields, FileProblem* problem) {
  const auto rows = fields.rows("phi", problem);
  if (!rows) return nullptr;
  if (rows->size() != 3) {
    *problem = {fields.line("phi"), "field 'phi' must be a 3x3 list of rows"};
    return nullptr;
  }
  PhiTheoryParams params;
  for (std::size_t r = 0; r < 3; ++r) {
    const std::vector<double>& row = (*rows)[r];
    if (row.size() != 3) {
      *problem = {fields.line("phi"), "row phi[" + std::to_string(r) + "] has " +
                                          std::to_string(row.size()) + " entries, expected 3"};
      return nullptr;
    }
    for (std::size_t c = 0; c < 3; ++c) {
      params.phi_n_s2_per_m2(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
    }
  }
  std::string why;
  auto model = PhiTheoryModel::create(params, &why);
  if (!model) *problem = model_problem(fields, why);
  return model;
}

std::unique_ptr<MaBsplineModel> ma_from(const AirframeFields& fields, FileProblem* problem) {
  MaBsplineParams params;
  const auto scale = fields.number("scale_factor", problem);
  if (!scale) return nullptr;
  params.scale_factor = *scale;
  struct Field {
    const char* key;
    std::vector<double>* target;
    bool required;
  };
  const Field tables[] = {
      {"cx_knots", &params.cx_knots_rad, true},  {"cx_coefs", &params.cx_coefs, true},
      {"cz_knots", &params.cz_knots_rad, true},  {"cz_coefs", &params.cz_coefs, true},
      {"cm_knots", &params.cm_knots_rad, false}, {"cm_coefs", &params.cm_coefs, false}};
  for (const Field& f : tables) {
    if (!f.required && !fields.has(f.key)) continue;
    auto values = fields.numbers(f.key, problem);
    if (!values) return nullptr;
    *f.target = std::move(*values);
  }
  if (params.cm_knots_rad.empty() != params.cm_coefs.empty()) {
    *problem = {fields.line(params.cm_knots_rad.empty() ? "cm_coefs" : "cm_knots"),
                "cm_knots and cm_coefs come together (the pitching-moment spline)"};
    return nullptr;
  }
  std::string why;
  auto model = MaBsplineModel::create(params, &why);
  if (!model) *problem = model_problem(fields, why);
  return model;
}

std::unique_ptr<LyuGlobalModel> lyu_from(const AirframeFields& fields, FileProblem* problem,
                                         const LyuGlobalOptions& options) {
  LyuGlobalParams params;
  const auto rho = fields.number("rho", problem);
  if (!rho) return nullptr;
  params.rho_kg_per_m3 = *rho;
  const std::pair<const char*, std::vector<double>*> tables[] = {
      {"kCL", &params.k_lift}, {"kCD", &params.k_drag},  {"kCY", &params.k_side},
      {"kCl", &params.k_roll}, {"kCm", &params.k_pitch}, {"kCn", &params.k_yaw}};
  for (const auto& [key, target] : tables) {
    auto values = fields.numbers(key, problem);
    if (!values) return nullptr;
    *target = std::move(*values);
  }
  std::string why;
  auto model = LyuGlobalModel::create(params, &why, options);
  if (!model) *problem = model_problem(fields, why);
  return model;
}

template <class Model, class Parse>
std::unique_ptr<Model> load_with(const fs::path& file, std::string* error, Parse parse) {
  FileProblem problem;
  const auto fields = read_airframe_fields(file, &problem);
  std::unique_ptr<Model> model = fields ? parse(*fields, &problem) : nullptr;
  if (!model) set_error(error, file, problem);
  return model;
}

// The `vehicle` section: every field but the damping derivatives required.
std::optional<VehicleDescription> vehicle_from(const AirframeFields& fields, FileProblem* problem) {
  VehicleDescription v;
  const std::pair<const char*, double*> scalars[] = {
      {"mass_kg", &v.mass_kg},
      {"motor_arm_y_m", &v.motor_arm_y_m},
      {"motor_arm_z_m", &v.motor_arm_z_m},
      {"motor_torque_coefficient_m", &v.motor_torque_coefficient_m},
      {"motor_max_thrust_n", &v.motor_max_thrust_n},
      {"motor_quadratic_k", &v.motor_quadratic_k},
      {"motor_time_constant_s", &v.motor_time_constant_s},
      {"wing_area_m2", &v.wing_area_m2},
      {"wing_span_m", &v.wing_span_m}};
  for (const auto& [key, target] : scalars) {
    const auto value = fields.number(key, problem);
    if (!value) return std::nullopt;
    *target = *value;
  }
  for (const auto& [key, target] : {std::pair{"roll_damping_per_rad", &v.roll_damping_per_rad},
                                    std::pair{"yaw_damping_per_rad", &v.yaw_damping_per_rad}}) {
    if (!fields.has(key)) continue;
    const auto value = fields.number(key, problem);
    if (!value) return std::nullopt;
    *target = *value;
  }
  const auto inertia = fields.numbers("inertia_kgm2", problem);
  if (!inertia) return std::nullopt;
  if (inertia->size() != 3) {
    *problem = {fields.line("inertia_kgm2"),
                "field 'inertia_kgm2' must be the 3 diagonal entries [Ixx, Iyy, Izz]"};
    return std::nullopt;
  }
  for (std::size_t i = 0; i < 3; ++i) v.inertia_kgm2[i] = (*inertia)[i];
  if (const char* why = vehicle_description_error(v)) {
    const std::string text(why);
    const std::string key =
        text.starts_with("cannot hover") ? "motor_max_thrust_n" : text.substr(0, text.find(' '));
    *problem = {fields.line(fields.has(key) ? key : "mass_kg"), "vehicle: " + text};
    return std::nullopt;
  }
  return v;
}

// The `sideslip` section: any SideslipParams coefficient, the rest keep their defaults.
bool sideslip_from(const AirframeFields& fields, SideslipParams* params, FileProblem* problem) {
  const std::pair<const char*, double*> coefficients[] = {
      {"side_force_slope_per_rad", &params->side_force_slope_per_rad},
      {"side_force_broadside", &params->side_force_broadside},
      {"yaw_moment_slope_per_rad", &params->yaw_moment_slope_per_rad},
      {"yaw_moment_broadside", &params->yaw_moment_broadside},
      {"roll_centre_shift", &params->roll_centre_shift}};
  for (const std::string& key : fields.keys()) {
    const auto* known = std::find_if(std::begin(coefficients), std::end(coefficients),
                                     [&](const auto& c) { return key == c.first; });
    if (known == std::end(coefficients)) {
      *problem = {fields.line(key), "sideslip: unknown field '" + key + "'"};
      return false;
    }
    const auto value = fields.number(key, problem);
    if (!value) return false;
    *known->second = *value;
  }
  return true;
}

// The format from the extension and the top-level fields.
std::string detect_format(const fs::path& file, const AirframeFields& fields,
                          FileProblem* problem) {
  if (file.extension() == ".json") return "lyu_global";
  if (fields.has("phi")) return "phi_theory";
  if (fields.has("scale_factor") || fields.has("cx_knots")) return "ma_bspline";
  *problem = {1,
              "not an airframe: neither 'phi' (phi_theory) nor 'scale_factor' (ma_bspline) found; "
              "a lyu_global airframe is a .json file"};
  return {};
}

std::unique_ptr<AeroModel> model_of_format(const std::string& format, const AirframeFields& fields,
                                           FileProblem* problem, const AirframeOptions& options) {
  if (format == "lyu_global") return lyu_from(fields, problem, options.lyu);
  if (format == "phi_theory") return phi_from(fields, problem);
  return ma_from(fields, problem);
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
  return load_with<PhiTheoryModel>(file, error, phi_from);
}

std::unique_ptr<MaBsplineModel> load_ma_bspline(const std::filesystem::path& file,
                                                std::string* error) {
  return load_with<MaBsplineModel>(file, error, ma_from);
}

std::unique_ptr<LyuGlobalModel> load_lyu_global(const std::filesystem::path& file,
                                                std::string* error,
                                                const LyuGlobalOptions& options) {
  return load_with<LyuGlobalModel>(file, error, [&](const AirframeFields& f, FileProblem* p) {
    return lyu_from(f, p, options);
  });
}

std::optional<AirframeFile> load_airframe_file(const std::filesystem::path& file,
                                               std::string* error, const AirframeOptions& options) {
  FileProblem problem;
  const auto fields = read_airframe_fields(file, &problem);
  AirframeFile out;
  if (fields) out.format = detect_format(file, *fields, &problem);
  if (!fields || out.format.empty()) {
    set_error(error, file, problem);
    return std::nullopt;
  }
  if (fields->has("vehicle")) {
    const auto section = fields->section("vehicle", &problem);
    if (section) out.vehicle = vehicle_from(*section, &problem);
    if (!out.vehicle) {
      set_error(error, file, problem);
      return std::nullopt;
    }
  }
  out.model = model_of_format(out.format, *fields, &problem, options);
  if (!out.model) {
    set_error(error, file, problem);
    return std::nullopt;
  }
  if (out.format == "lyu_global" || !options.sideslip) return out;
  SideslipParams sideslip = options.sideslip_params;
  if (out.vehicle) {
    sideslip.reference_area_m2 = out.vehicle->wing_area_m2;
    sideslip.reference_span_m = out.vehicle->wing_span_m;
  }
  if (fields->has("sideslip")) {
    const auto section = fields->section("sideslip", &problem);
    if (!section || !sideslip_from(*section, &sideslip, &problem)) {
      set_error(error, file, problem);
      return std::nullopt;
    }
  }
  std::string why;
  out.model = SideslipAirframe::create(std::move(out.model), sideslip, &why);
  if (!out.model) {
    set_error(error, file, {fields->line("sideslip"), why});
    return std::nullopt;
  }
  return out;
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
  auto file = load_airframe_file(airframe_dir / file_name, error, options);
  if (!file) return nullptr;
  return std::move(file->model);
}

}  // namespace apflight::aero
