# SPDX-License-Identifier: BSD-3-Clause
# The message bus: generated messages + static topic storage + typed publish/subscribe.
add_library(apflight_bus STATIC topic_buffer.cpp ${APFLIGHT_GENERATED_DIR}/apflight/msg/topics.cpp)
add_dependencies(apflight_bus apflight_msg_gen)
target_link_libraries(apflight_bus PUBLIC apflight_build_flags Threads::Threads)
add_library(apflight::bus ALIAS apflight_bus)

apflight_test(NAME bus SOURCES test/bus_test.cpp DEPENDS apflight::bus)
apflight_test(NAME field_vector SOURCES test/field_vector_test.cpp DEPENDS apflight::bus Eigen3::Eigen)
apflight_benchmark(SOURCES bench/bus_bench.cpp DEPENDS apflight::bus)
