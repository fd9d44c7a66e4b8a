# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME work_queue SOURCES work_queue.cpp DEPENDS apflight::bus apflight::time Threads::Threads)
apflight_test(NAME work_queue SOURCES test/work_queue_test.cpp DEPENDS apflight::work_queue)
apflight_test(NAME work_queue_threaded SOURCES test/threaded_test.cpp DEPENDS apflight::work_queue)
apflight_test(NAME zero_alloc SOURCES test/zero_alloc_test.cpp DEPENDS apflight::work_queue NO_SANITIZE)
