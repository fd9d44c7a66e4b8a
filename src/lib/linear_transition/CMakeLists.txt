#Conventional linear transition(Lyu et al .2018) : pitch ramps with altitude hold.
apflight_library(NAME linear_transition SOURCES linear_transition.cpp DEPENDS
                     Eigen3::Eigen apflight::model_flatness)
