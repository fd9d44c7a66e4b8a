#pragma once
// Loading the virtual airframes from sitl/airframes/ (set-up code: allocates, never throws).
// Every failure returns nullptr and, if error != nullptr, a message "<file>: <problem>".
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/lyu_global_model.hpp"
#include "aero/ma_bspline_model.hpp"
#include "aero/phi_theory_model.hpp"

namespace apflight::aero {

// "phi_theory", "ma_bspline", "lyu_global".
std::vector<std::string> airframe_names();

// The data file of an airframe name ("" for an unknown name): phi_theory.yaml,
// ma_bspline.yaml, lyu_global.json.
std::string airframe_file_name(std::string_view name);

// The directory holding the airframe files: $APFLIGHT_AIRFRAME_DIR if set, else
// $APFLIGHT_SOURCE_DIR/sitl/airframes if set, else the source tree this library was built from.
std::filesystem::path default_airframe_dir();

// By name, from airframe_dir/<airframe_file_name(name)>.
std::unique_ptr<AeroModel> load_airframe(std::string_view name,
                                         const std::filesystem::path& airframe_dir,
                                         std::string* error);

// The concrete models from a given file.
std::unique_ptr<PhiTheoryModel> load_phi_theory(const std::filesystem::path& file,
                                                std::string* error);
std::unique_ptr<MaBsplineModel> load_ma_bspline(const std::filesystem::path& file,
                                                std::string* error);
std::unique_ptr<LyuGlobalModel> load_lyu_global(const std::filesystem::path& file,
                                                std::string* error,
                                                const LyuGlobalOptions& options = {});

}  // namespace apflight::aero
