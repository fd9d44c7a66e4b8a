# Command-line programs (apflight-plan, apflight-sitl, apflight-gcs, ...).
apflight_add_subdirs()
