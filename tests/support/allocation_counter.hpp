// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Counts every global operator new of the test binary (the replacements live in
// allocation_counter.cpp, a separate translation unit so GCC's -Wmismatched-new-delete
// does not see malloc/free pairs inlined into std containers).
long allocation_count();
