apflight_library(NAME module)
