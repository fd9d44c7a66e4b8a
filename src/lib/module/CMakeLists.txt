# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME module)
