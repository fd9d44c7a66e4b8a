# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME dshot SOURCES dshot_frame.cpp dshot_line.cpp motor_output.cpp
  DEPENDS apflight::motor)
apflight_test(NAME dshot
  SOURCES test/dshot_frame_test.cpp test/dshot_line_test.cpp test/motor_output_test.cpp
  DEPENDS apflight::dshot)
apflight_fuzz(NAME dshot_decoder SOURCES fuzz/dshot_decoder_fuzz.cpp DEPENDS apflight::dshot)
