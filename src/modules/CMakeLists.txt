# One folder per module (apflight_module), built when the board selects it.
apflight_add_subdirs()
