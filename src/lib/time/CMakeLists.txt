apflight_library(NAME time SOURCES clock.cpp)
