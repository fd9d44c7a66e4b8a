# SPDX-License-Identifier: BSD-3-Clause
#Conventional linear transition(Lyu et al .2018) : pitch ramps with altitude hold.
apflight_library(NAME linear_transition SOURCES linear_transition.cpp DEPENDS
                     Eigen3::Eigen apflight::model_flatness)
apflight_test(NAME linear_transition SOURCES test/linear_transition_test.cpp DEPENDS apflight::linear_transition)
