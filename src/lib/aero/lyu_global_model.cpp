// SPDX-License-Identifier: BSD-3-Clause
#include "aero/lyu_global_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "aero/air_angles.hpp"

namespace apflight::aero {

namespace {

// ---- The regressor layout (sitl/airframes/README.md), resolved at compile time -------------

enum class Basis : std::uint8_t { kLinear, kLinearPlusPi, kLinearMinusPi, kLift, kSide, kPitch };
constexpr int kBasisSize[] = {2, 2, 2, 9, 3, 6};      // B, B1, B3, N_L, N_Y, N_M
constexpr int kBasisOffset[] = {0, 2, 4, 6, 15, 18};  // into the per-call basis value array
constexpr int kNumBasisValues = 24;

// Internal coefficient order: pitch before roll and yaw, so that the default plant (no roll/yaw
// moments) evaluates a prefix of the segment list.
enum Coefficient : int { kLiftC, kDragC, kSideC, kPitchC, kRollC, kYawC, kNumCoefficients };

struct WindowSpec {
  double a1_deg, k1_per_rad, a2_deg, k2_per_rad;
};
struct SegmentSpec {
  Basis basis;
  WindowSpec window;
};

constexpr WindowSpec kWrapLow{-190, 1, -170, 1};
constexpr WindowSpec kWrapHigh{170, 1, 190, 1};
constexpr WindowSpec kPreStall{-11, 20, 18, 10};
constexpr Basis kB = Basis::kLinear, kB1 = Basis::kLinearPlusPi, kB3 = Basis::kLinearMinusPi;
constexpr Basis kNL = Basis::kLift, kNY = Basis::kSide, kNM = Basis::kPitch;

constexpr SegmentSpec kLiftLayout[] = {{kB1, kWrapLow},
                                       {kNL, {-170, 1, -20, 0.5}},
                                       {kB, kPreStall},
                                       {kNL, {18, 10, 170, 1}},
                                       {kB3, kWrapHigh}};
constexpr SegmentSpec kDragLayout[] = {{kB1, kWrapLow},
                                       {kNL, {-170, 1, -10, 0.5}},
                                       {kB, kPreStall},
                                       {kNL, {18, 10, 170, 1}},
                                       {kB3, kWrapHigh}};
constexpr SegmentSpec kSideLayout[] = {{kB1, kWrapLow},
                                       {kNY, {-170, 1, -90, 1}},
                                       {kNY, {-90, 1, -11, 1}},
                                       {kNY, {20, 1, 170, 1}},
                                       {kB3, kWrapHigh}};
constexpr SegmentSpec kRollLayout[] = {
    {kB1, kWrapLow},        {kNY, {-170, 1, -90, 5}}, {kNY, {-90, 5, -20, 0.5}}, {kB, kPreStall},
    {kNY, {90, 5, 170, 1}}, {kNY, {18, 10, 90, 5}},   {kB3, kWrapHigh}};
constexpr SegmentSpec kPitchLayout[] = {{kB1, kWrapLow},
                                        {kNM, {-170, 1, -20, 0.5}},
                                        {kB, kPreStall},
                                        {kNM, {18, 10, 170, 1}},
                                        {kB3, kWrapHigh}};
constexpr SegmentSpec kYawLayout[] = {{kB1, kWrapLow},
                                      {kNY, {-170, 1, -10, 10}},
                                      {kB, {-10, 10, 18, 10}},
                                      {kNY, {0, 0.5, 170, 1}},
                                      {kB3, kWrapHigh}};

// Window gains in use. exp(k alpha) for all of them comes from one exp(alpha / 2) by
// squaring/multiplying (k = 1 = 2 * 0.5, 5 = 4 + 1, 10 = 2 * 5, 20 = 2 * 10): one libm call.
constexpr double kGains[] = {0.5, 1.0, 5.0, 10.0, 20.0};
constexpr int kNumGains = 5;
constexpr int gain_index(double k) {
  for (int i = 0; i < kNumGains; ++i) {
    if (kGains[i] == k) return i;
  }
  return -1;
}

// A sigmoid edge s(alpha) = 1 / (1 + exp(k (alpha - a))); window = s(a2, k2) - s(a1, k1).
struct Edge {
  double a_deg = 0.0;
  double k_per_rad = 0.0;
  int gain = -1;
};
struct Segment {
  Basis basis = Basis::kLinear;
  int coefficient = 0;
  int k_offset = 0;  // first entry in the concatenated coefficient vector
  int edge_1 = 0;    // (a1, k1)
  int edge_2 = 0;    // (a2, k2)
};
constexpr int kMaxSegments = 40;

struct CompiledLayout {
  std::array<Edge, LyuGlobalModel::kMaxEdges> edges{};
  int num_edges = 0;
  std::array<Segment, kMaxSegments> segments{};
  int num_segments = 0;
  int num_segments_without_roll_yaw = 0;  // segments of lift, drag, side, pitch
  std::array<int, kNumCoefficients> vector_size{};
  std::array<int, kNumCoefficients> vector_offset{};
  bool valid = true;  // every gain supported, capacities respected
};

constexpr int find_or_add_edge(CompiledLayout& layout, double a_deg, double k) {
  for (int i = 0; i < layout.num_edges; ++i) {
    if (layout.edges[i].a_deg == a_deg && layout.edges[i].k_per_rad == k) return i;
  }
  if (layout.num_edges == LyuGlobalModel::kMaxEdges || gain_index(k) < 0) layout.valid = false;
  if (layout.num_edges == LyuGlobalModel::kMaxEdges) return 0;
  layout.edges[layout.num_edges] = Edge{a_deg, k, gain_index(k)};
  return layout.num_edges++;
}

template <int N>
constexpr void add_coefficient(CompiledLayout& layout, int coefficient,
                               const SegmentSpec (&specs)[N]) {
  int offset = 0;
  for (int c = 0; c < kNumCoefficients; ++c) offset += layout.vector_size[c];
  layout.vector_offset[coefficient] = offset;
  for (const SegmentSpec& spec : specs) {
    if (layout.num_segments == kMaxSegments) {
      layout.valid = false;
      return;
    }
    Segment& seg = layout.segments[layout.num_segments++];
    seg.basis = spec.basis;
    seg.coefficient = coefficient;
    seg.k_offset = offset;
    seg.edge_1 = find_or_add_edge(layout, spec.window.a1_deg, spec.window.k1_per_rad);
    seg.edge_2 = find_or_add_edge(layout, spec.window.a2_deg, spec.window.k2_per_rad);
    offset += kBasisSize[static_cast<int>(spec.basis)];
    layout.vector_size[coefficient] += kBasisSize[static_cast<int>(spec.basis)];
  }
}

constexpr CompiledLayout compile_layout() {
  CompiledLayout layout;
  add_coefficient(layout, kLiftC, kLiftLayout);
  add_coefficient(layout, kDragC, kDragLayout);
  add_coefficient(layout, kSideC, kSideLayout);
  add_coefficient(layout, kPitchC, kPitchLayout);
  layout.num_segments_without_roll_yaw = layout.num_segments;
  add_coefficient(layout, kRollC, kRollLayout);
  add_coefficient(layout, kYawC, kYawLayout);
  return layout;
}

constexpr CompiledLayout kLayout = compile_layout();
static_assert(kLayout.valid, "unsupported window gain or layout capacity exceeded");
static_assert(kLayout.vector_size[kLiftC] == LyuGlobalModel::kVectorSizes[0] &&
                  kLayout.vector_size[kDragC] == LyuGlobalModel::kVectorSizes[1] &&
                  kLayout.vector_size[kSideC] == LyuGlobalModel::kVectorSizes[2] &&
                  kLayout.vector_size[kRollC] == LyuGlobalModel::kVectorSizes[3] &&
                  kLayout.vector_size[kPitchC] == LyuGlobalModel::kVectorSizes[4] &&
                  kLayout.vector_size[kYawC] == LyuGlobalModel::kVectorSizes[5],
              "regressor layout does not match the documented vector sizes");
static_assert(kLayout.vector_offset[kYawC] + kLayout.vector_size[kYawC] ==
              LyuGlobalModel::kNumCoefficientValues);

constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace

std::unique_ptr<LyuGlobalModel> LyuGlobalModel::create(const LyuGlobalParams& params,
                                                       std::string* error,
                                                       const LyuGlobalOptions& options) {
  auto fail = [error](std::string message) -> std::unique_ptr<LyuGlobalModel> {
    if (error) *error = std::move(message);
    return nullptr;
  };
  if (!std::isfinite(params.rho_kg_per_m3) || params.rho_kg_per_m3 <= 0.0) {
    return fail("rho must be finite and > 0, got " + std::to_string(params.rho_kg_per_m3));
  }
  struct Named {
    const char* name;
    const std::vector<double>* values;
    int coefficient;
  };
  const Named vectors[] = {{"kCL", &params.k_lift, kLiftC},   {"kCD", &params.k_drag, kDragC},
                           {"kCY", &params.k_side, kSideC},   {"kCl", &params.k_roll, kRollC},
                           {"kCm", &params.k_pitch, kPitchC}, {"kCn", &params.k_yaw, kYawC}};
  std::unique_ptr<LyuGlobalModel> model(new LyuGlobalModel());
  for (const Named& v : vectors) {
    const int expected = kLayout.vector_size[v.coefficient];
    if (static_cast<int>(v.values->size()) != expected) {
      return fail(std::string(v.name) + " has " + std::to_string(v.values->size()) +
                  " entries, expected " + std::to_string(expected));
    }
    for (int j = 0; j < expected; ++j) {
      const double value = (*v.values)[static_cast<std::size_t>(j)];
      if (!std::isfinite(value)) {
        return fail(std::string(v.name) + "[" + std::to_string(j) + "] is not finite");
      }
      model->k_[static_cast<std::size_t>(kLayout.vector_offset[v.coefficient] + j)] = value;
    }
  }
  model->rho_kg_per_m3_ = params.rho_kg_per_m3;
  model->options_ = options;
  for (int i = 0; i < kLayout.num_edges; ++i) {
    const Edge& e = kLayout.edges[i];
    model->edge_scale_[static_cast<std::size_t>(i)] = std::exp(-e.k_per_rad * e.a_deg * kDegToRad);
  }
  return model;
}

void LyuGlobalModel::evaluate(const AirFlow& flow, bool with_roll_yaw, bool with_roll_yaw_offsets,
                              double out[6]) const {
  const double alpha = flow.angles.alpha_rad, beta = flow.angles.beta_rad;
  // exp(k alpha) for the five gains from one exp (|20 alpha| <= 63: no overflow).
  double exp_k_alpha[kNumGains];
  exp_k_alpha[0] = std::exp(0.5 * alpha);
  exp_k_alpha[1] = exp_k_alpha[0] * exp_k_alpha[0];
  const double exp_2_alpha = exp_k_alpha[1] * exp_k_alpha[1];
  exp_k_alpha[2] = exp_2_alpha * exp_2_alpha * exp_k_alpha[1];
  exp_k_alpha[3] = exp_k_alpha[2] * exp_k_alpha[2];
  exp_k_alpha[4] = exp_k_alpha[3] * exp_k_alpha[3];

  double sigmoid[kMaxEdges];
  for (int i = 0; i < kLayout.num_edges; ++i) {
    sigmoid[i] = 1.0 / (1.0 + exp_k_alpha[kLayout.edges[i].gain] * edge_scale_[i]);
  }

  const double sa = flow.sin_alpha, ca = flow.cos_alpha;
  const double sb = flow.sin_beta, cb = flow.cos_beta;
  const double cb2 = cb * cb, sb2 = sb * sb, abs_sb = std::abs(sb);
  const double sa2 = sa * sa, ca2 = ca * ca;
  const double basis[kNumBasisValues] = {
      // B, B1, B3
      cb2, alpha * cb2, cb2, (alpha + std::numbers::pi) * cb2, cb2,
      (alpha - std::numbers::pi) * cb2,
      // N_L
      cb2 * ca2 * ca, ca * sb2, ca * cb2 * sa2, sa * ca2 * cb2, sa * sb2, sa2 * sa * cb2,
      abs_sb * cb * ca2, sa * ca * cb * abs_sb, abs_sb * cb * sa2,
      // N_Y
      beta * std::abs(beta) * sb2, sb * cb * ca, sb * cb * sa,
      // N_M
      cb2 * ca2, sb2, cb2 * sa2, abs_sb * cb * ca, sa * ca * cb2, abs_sb * cb * sa};

  for (int c = 0; c < kNumCoefficients; ++c) out[c] = 0.0;
  const int num_segments =
      with_roll_yaw ? kLayout.num_segments : kLayout.num_segments_without_roll_yaw;
  for (int s = 0; s < num_segments; ++s) {
    const Segment& seg = kLayout.segments[s];
    if (!with_roll_yaw_offsets && s >= kLayout.num_segments_without_roll_yaw &&
        (seg.basis == Basis::kLinear || seg.basis == Basis::kLinearPlusPi ||
         seg.basis == Basis::kLinearMinusPi)) {
      continue;  // a beta-even (cos^2(beta)) block of Cl or Cn
    }
    const int b = static_cast<int>(seg.basis);
    const double* values = basis + kBasisOffset[b];
    const double* k = k_.data() + seg.k_offset;
    double dot = 0.0;
    for (int j = 0; j < kBasisSize[b]; ++j) dot += k[j] * values[j];
    out[seg.coefficient] += (sigmoid[seg.edge_2] - sigmoid[seg.edge_1]) * dot;
  }
}

LyuCoefficients LyuGlobalModel::coefficients(double alpha_rad, double beta_rad) const {
  const double alpha =
      std::isfinite(alpha_rad) ? std::remainder(alpha_rad, 2.0 * std::numbers::pi) : 0.0;
  const double beta = std::isfinite(beta_rad)
                          ? std::clamp(beta_rad, -std::numbers::pi / 2, std::numbers::pi / 2)
                          : 0.0;
  AirFlow flow;
  flow.angles.alpha_rad = alpha;
  flow.angles.beta_rad = beta;
  flow.sin_alpha = std::sin(alpha);
  flow.cos_alpha = std::cos(alpha);
  flow.sin_beta = std::sin(beta);
  flow.cos_beta = std::cos(beta);
  double c[kNumCoefficients];
  evaluate(flow, true, true, c);
  return LyuCoefficients{c[kLiftC], c[kDragC], c[kSideC], c[kRollC], c[kPitchC], c[kYawC]};
}

AeroWrench LyuGlobalModel::wrench(const Eigen::Vector3d& v_air_b_mps) const {
  AeroWrench out;
  Eigen::Vector3d v;
  if (!sanitize_air_velocity(v_air_b_mps, &v)) return out;
  const AirFlow flow = air_flow(v);
  double c[kNumCoefficients];
  evaluate(flow, options_.roll_yaw_moments, options_.roll_yaw_offsets, c);
  const double speed = flow.angles.airspeed_mps;
  const double q = 0.5 * rho_kg_per_m3_ * speed * speed;
  const double sa = flow.sin_alpha, ca = flow.cos_alpha;
  // F_S = q [-CD, CY, -CL] rotated about y into B.
  out.force_b_n = q * Eigen::Vector3d(-c[kDragC] * ca + c[kLiftC] * sa, c[kSideC],
                                      -c[kDragC] * sa - c[kLiftC] * ca);
  out.moment_b_nm = q * Eigen::Vector3d(options_.roll_yaw_moments ? c[kRollC] : 0.0, c[kPitchC],
                                        options_.roll_yaw_moments ? c[kYawC] : 0.0);
  return out;
}

}  // namespace apflight::aero
