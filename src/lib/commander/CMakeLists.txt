apflight_library(NAME commander SOURCES commander.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME commander SOURCES test/commander_test.cpp DEPENDS apflight::commander)
