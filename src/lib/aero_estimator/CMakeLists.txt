# Online estimate of the MPC's aerodynamic parameter c_z from the accelerometer (paper Sec. IV-C).
apflight_library(NAME aero_estimator SOURCES cz_estimator.cpp)
apflight_test(NAME aero_estimator SOURCES test/cz_estimator_test.cpp DEPENDS apflight::aero_estimator)
