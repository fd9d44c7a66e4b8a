// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Configuration of the SITL tail-sitter plant: a plain struct with documented defaults and units.
// Defaults: the 2.0 kg airframe of ../shared/aero/README.md, motor geometry as suggested there.
#include <Eigen/Core>

#include <array>
#include <numbers>

#include "aero/vehicle_description.hpp"
#include "constants/constants.hpp"
#include "motor/motor_curve.hpp"

namespace apflight::sitl {

inline constexpr int kNumMotors = 4;

// Thrust model geometry of the paper (eq. thrust-model): motor i sits at (0, y_i, z_i) in B with
// y = (+d_y, +d_y, -d_y, -d_y), z = (+d_z, -d_z, +d_z, -d_z), and thrusts along +x_B.
struct MotorGeometry {
  double arm_y_m = 0.23;                // d_y, lateral displacement (toward the wing tips)
  double arm_z_m = 0.10;                // d_z, displacement toward the belly / back
  double torque_coefficient_m = 0.016;  // c_M, propeller drag torque about x_B per newton of thrust
};

// Gyroscopic moment of the spinning rotors, -omega x h_rotors (off by default, as in the paper).
// Spin directions follow the drag-torque signs: motors 1, 2 spin about -x_B, motors 3, 4 about
// +x_B.
struct RotorGyroParams {
  bool enabled = false;
  double rotor_inertia_kgm2 = 6.0e-5;  // propeller + motor bell about the spin axis (9.4 in prop)
  double thrust_coefficient_n_per_radps2 = 1.4e-5;  // f = k Omega^2 (12 N at about 925 rad/s)
};

// Ground plane at z = 0 (NED). The contact is a point below the centre of mass (orientation
// independent: the tail-sitter stands on its tail; tipping over is not modelled).
struct GroundParams {
  double contact_height_m = 0.0;      // CoM height above the ground when resting (z = -this)
  double friction_coefficient = 0.6;  // Coulomb friction on horizontal velocity while in contact
  double rate_hold_time_constant_s = 0.05;  // body rates decay with this while resting
  double contact_tolerance_m = 1.0e-6;      // "at ground level" band for the contact decision
};

// CVODE (Adams, fixed-point iteration). Its history is kept across step boundaries: the held
// inputs only make the thrust's derivative jump there (the thrust itself is continuous), and a
// restart (CVodeReInit drops to order 1) costs about 10x the right-hand-side evaluations and
// loses accuracy (measured: see the plant's tests and BM_PlantStep). Restarts happen only when
// the state is modified (touchdown, friction, renormalisation) or the wind or contact changes.
// Tolerances: at 1e-6 CVODE takes about one internal step per 1 ms physics step; tighter ones
// cost more steps without improving the result much (the error is dominated by the input
// discontinuities at the step boundaries, see the RK4 reference test).
struct IntegratorParams {
  double relative_tolerance = 1.0e-6;
  double absolute_tolerance = 1.0e-8;  // same for all states (m, m/s, quaternion, rad/s)
  long max_internal_steps = 20000;     // per step() call
  // |(|q| - 1)| above which the quaternion is renormalised (and CVODE restarted). The rotation
  // always uses the normalised quaternion, so the slow drift of |q| between renormalisations
  // has no physical effect. 0: renormalise at every step.
  double quaternion_renormalization_threshold = 1.0e-6;
  // A wind change larger than this between two steps (a gust step) restarts CVODE; smaller
  // changes (a turbulence model updated every step) are continuous enough for the history.
  double wind_step_restart_threshold_mps = 0.5;
  // First internal step of the retry after a CVODE failure, as a fraction of the physics step.
  double retry_initial_step_fraction = 1.0e-3;
  // Restart CVODE at every step (for comparison only: slower and less accurate).
  bool reinit_every_step = false;
};

// Aerodynamic roll and yaw rate damping, the dynamic derivatives the static airframe data lack
// (sitl/airframes/README.md, "Rate damping"): in frame B,
//   M_Bx += q S b C_lp (p b / 2V),  M_Bz += q S b C_nr (r b / 2V),  i.e. (rho S b^2 V / 4) C p,
// with V the airspeed and p, r the body rates about x_B and z_B. They damp the lateral motion the
// sideslip moments (dihedral, weathercock) excite. Zero coefficients: none. Only with an airframe.
struct AeroRateDamping {
  double air_density_kg_per_m3 = 1.225;
  double reference_area_m2 = 0.25;      // S
  double reference_span_m = 1.10;       // b
  double roll_damping_per_rad = -0.45;  // C_lp
  double yaw_damping_per_rad = -0.03;   // C_nr
};

struct PlantParams {
  double mass_kg = 2.0;
  Eigen::Matrix3d inertia_kgm2 =
      Eigen::Vector3d(0.01715066, 0.01818037, 0.01987597).asDiagonal().toDenseMatrix();
  double gravity_mps2 = kGravity_mps2;  // along +z (NED)
  MotorGeometry geometry;
  motor::MotorCurve motor_curve{12.0, 0.7};  // thrust target from commanded throttle
  double motor_time_constant_s = 0.076;      // first-order thrust response
  RotorGyroParams rotor_gyro;
  GroundParams ground;
  IntegratorParams integrator;
  // Half-angle of the cone about the span axis (pure sideslip) inside which the aerodynamic
  // wrench is blended towards its alpha-independent value on the axis (see continuous_aero.hpp):
  // without it lyu_global is discontinuous there and CVODE fails in a crosswind hover.
  // 0: the model as it is.
  double aero_span_cone_half_angle_rad = 5.0 * std::numbers::pi / 180.0;
  AeroRateDamping aero_rate_damping;
};

// nullptr if the parameters are usable, otherwise a static description of the first problem
// (among them: motors that cannot lift the vehicle, aero::thrust_to_weight <= 1).
const char* plant_params_error(const PlantParams& params);

// The vehicle of an airframe file as the plant's truth: mass, inertia, motor geometry and curve,
// time constant and the reference wing of the rate damping. Everything else stays.
void apply_vehicle_description(const aero::VehicleDescription& vehicle, PlantParams* params);

}  // namespace apflight::sitl
