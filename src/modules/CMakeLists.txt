# SPDX-License-Identifier: BSD-3-Clause
# One folder per module (apflight_module), built when the board selects it.
apflight_add_subdirs()
