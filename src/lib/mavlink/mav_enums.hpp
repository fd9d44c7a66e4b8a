// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The MAVLink enumeration values apflight uses (MAVLink common/minimal definitions).
#include <cstdint>

namespace apflight::mavlink {

inline constexpr uint8_t kMavTypeGcs = 6;
inline constexpr uint8_t kMavTypeVtolTailsitterQuadrotor = 20;
inline constexpr uint8_t kMavAutopilotGeneric = 0;
inline constexpr uint8_t kMavVersion = 3;

// MAV_MODE_FLAG
inline constexpr uint8_t kModeFlagCustomModeEnabled = 1;
inline constexpr uint8_t kModeFlagAutoEnabled = 4;
inline constexpr uint8_t kModeFlagGuidedEnabled = 8;
inline constexpr uint8_t kModeFlagStabilizeEnabled = 16;
inline constexpr uint8_t kModeFlagSafetyArmed = 128;

// MAV_STATE
inline constexpr uint8_t kMavStateStandby = 3;
inline constexpr uint8_t kMavStateActive = 4;
inline constexpr uint8_t kMavStateCritical = 5;

// MAV_VTOL_STATE, MAV_LANDED_STATE
inline constexpr uint8_t kVtolTransitionToFw = 1;
inline constexpr uint8_t kVtolTransitionToMc = 2;
inline constexpr uint8_t kVtolMc = 3;
inline constexpr uint8_t kVtolFw = 4;
inline constexpr uint8_t kLandedOnGround = 1;
inline constexpr uint8_t kLandedInAir = 2;
inline constexpr uint8_t kLandedTakeoff = 3;
inline constexpr uint8_t kLandedLanding = 4;

// MAV_RESULT
inline constexpr uint8_t kResultAccepted = 0;
inline constexpr uint8_t kResultTemporarilyRejected = 1;
inline constexpr uint8_t kResultDenied = 2;
inline constexpr uint8_t kResultUnsupported = 3;
inline constexpr uint8_t kResultFailed = 4;
inline constexpr uint8_t kResultInProgress = 5;

// MAV_FRAME
inline constexpr uint8_t kFrameGlobal = 0;
inline constexpr uint8_t kFrameMission = 2;
inline constexpr uint8_t kFrameGlobalRelativeAlt = 3;
inline constexpr uint8_t kFrameGlobalInt = 5;
inline constexpr uint8_t kFrameGlobalRelativeAltInt = 6;
// A global frame whose altitude is above home (the others: above mean sea level).
constexpr bool relative_altitude(uint8_t frame) {
  return frame == kFrameGlobalRelativeAlt || frame == kFrameGlobalRelativeAltInt;
}

// MAV_MISSION_TYPE, MAV_MISSION_RESULT
inline constexpr uint8_t kMissionTypeMission = 0;
inline constexpr uint8_t kMissionTypeAll = 255;
inline constexpr uint8_t kMissionAccepted = 0;
inline constexpr uint8_t kMissionError = 1;
inline constexpr uint8_t kMissionUnsupportedFrame = 2;
inline constexpr uint8_t kMissionUnsupported = 3;
inline constexpr uint8_t kMissionNoSpace = 4;
inline constexpr uint8_t kMissionInvalid = 5;
inline constexpr uint8_t kMissionInvalidParam1 = 6;  // .. kMissionInvalidParam1 + 6: param7
inline constexpr uint8_t kMissionInvalidSequence = 13;
inline constexpr uint8_t kMissionDenied = 14;
inline constexpr uint8_t kMissionOperationCancelled = 15;

// MAV_CMD
inline constexpr uint16_t kCmdNavWaypoint = 16;
inline constexpr uint16_t kCmdNavLoiterUnlim = 17;
inline constexpr uint16_t kCmdNavLoiterTime = 19;
inline constexpr uint16_t kCmdNavReturnToLaunch = 20;
inline constexpr uint16_t kCmdNavLand = 21;
inline constexpr uint16_t kCmdNavTakeoff = 22;
inline constexpr uint16_t kCmdDoSetMode = 176;
inline constexpr uint16_t kCmdDoChangeSpeed = 178;
inline constexpr uint16_t kCmdDoReposition = 192;
inline constexpr uint16_t kCmdMissionStart = 300;
inline constexpr uint16_t kCmdComponentArmDisarm = 400;
inline constexpr float kForceDisarmMagic = 21196.0F;  // param2 of ARM_DISARM: disarm in flight

// MAV_PARAM_TYPE
inline constexpr uint8_t kParamTypeInt32 = 6;
inline constexpr uint8_t kParamTypeReal32 = 9;

// MAV_SYS_STATUS_SENSOR
inline constexpr uint32_t kSensorGyro = 1;
inline constexpr uint32_t kSensorAccel = 2;
inline constexpr uint32_t kSensorMag = 4;
inline constexpr uint32_t kSensorAbsPressure = 8;
inline constexpr uint32_t kSensorDiffPressure = 16;
inline constexpr uint32_t kSensorGps = 32;
inline constexpr uint32_t kSensorAngularRateControl = 1024;
inline constexpr uint32_t kSensorAttitudeStabilization = 2048;
inline constexpr uint32_t kSensorXyPositionControl = 8192;
inline constexpr uint32_t kSensorMotorOutputs = 32768;

}  // namespace apflight::mavlink
