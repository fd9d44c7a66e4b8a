// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Loading the virtual airframes from sitl/airframes/ or any file in one of their three formats
// (set-up code: allocates, never throws). Every failure returns nullptr (nullopt) and, if
// error != nullptr, a message "<file>:<line>: <problem>".
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/lyu_global_model.hpp"
#include "aero/ma_bspline_model.hpp"
#include "aero/phi_theory_model.hpp"
#include "aero/sideslip_model.hpp"
#include "aero/vehicle_description.hpp"

namespace apflight::aero {

// "phi_theory", "ma_bspline", "lyu_global".
std::vector<std::string> airframe_names();

// The data file of an airframe name ("" for an unknown name): phi_theory.yaml,
// ma_bspline.yaml, lyu_global.json.
std::string airframe_file_name(std::string_view name);

// The directory holding the airframe files: $APFLIGHT_AIRFRAME_DIR if set, else
// $APFLIGHT_SOURCE_DIR/sitl/airframes if set, else the source tree this library was built from.
std::filesystem::path default_airframe_dir();

// The airframe as the SITL plant flies it (sitl/airframes/README.md). The defaults are the
// plant's physics; the baselines that may know the model load the bare data with the
// load_<model> functions below.
struct AirframeOptions {
  // phi_theory, ma_bspline: plus the sideslip wrench of sideslip_model.hpp (their data have no
  // lateral-directional terms). false: the bare data model.
  bool sideslip = true;
  SideslipParams sideslip_params;
  // lyu_global keeps its own side force CY, and here also the sideslip part of its roll and yaw
  // moments Cl, Cn (not their values at zero sideslip; sitl/airframes/README.md).
  LyuGlobalOptions lyu{.roll_yaw_moments = true, .roll_yaw_offsets = false};
};

// By name, from airframe_dir/<airframe_file_name(name)>.
std::unique_ptr<AeroModel> load_airframe(std::string_view name,
                                         const std::filesystem::path& airframe_dir,
                                         std::string* error, const AirframeOptions& options = {});

// The concrete models from a given file.
std::unique_ptr<PhiTheoryModel> load_phi_theory(const std::filesystem::path& file,
                                                std::string* error);
std::unique_ptr<MaBsplineModel> load_ma_bspline(const std::filesystem::path& file,
                                                std::string* error);
std::unique_ptr<LyuGlobalModel> load_lyu_global(const std::filesystem::path& file,
                                                std::string* error,
                                                const LyuGlobalOptions& options = {});

// An airframe file of any of the three formats (sitl/airframes/README.md, "Your own
// airframe"): the format is the file's (a .json file is lyu_global; a YAML file with 'phi' is
// phi_theory, with 'scale_factor' ma_bspline). Besides the tables it may hold a `vehicle`
// section (every field required when present) and, for phi_theory and ma_bspline, a `sideslip`
// section of SideslipParams coefficients (each optional; S and b are the vehicle's wing when it
// has a vehicle section).
struct AirframeFile {
  std::string format;  // "phi_theory" | "ma_bspline" | "lyu_global"
  std::unique_ptr<AeroModel> model;
  std::optional<VehicleDescription> vehicle;
};
std::optional<AirframeFile> load_airframe_file(const std::filesystem::path& file,
                                               std::string* error,
                                               const AirframeOptions& options = {});

}  // namespace apflight::aero
