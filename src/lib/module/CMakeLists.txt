apflight_library(NAME module SOURCES module.cpp)
