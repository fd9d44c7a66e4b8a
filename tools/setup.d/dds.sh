# SPDX-License-Identifier: BSD-3-Clause
# DDS offboard link (issue 8): Cyclone DDS is in the base package list; the cross-vendor
# interoperability test also needs eProsima Fast DDS and its IDL code generator (Java).
install_packages libfastrtps-dev libfastcdr-dev fastddsgen
