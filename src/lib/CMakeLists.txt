# SPDX-License-Identifier: BSD-3-Clause
# Every folder here is one library with its own CMakeLists.txt (apflight_library + tests).
apflight_add_subdirs(time bus work_queue param ulog module)
