// The exact core's room: every header of geometry/exact/internal/ includes this first, so that
// including one from outside the core (which alone, with its white-box tests, defines
// OFS_EXACT_INTERNAL: CMakeLists.txt) does not compile and says why (ctest Rooms.*).
#pragma once
#ifndef OFS_EXACT_INTERNAL
#error "geometry/exact/internal/ is private to the exact core (geometry/exact/): include geometry/exact/exact.h"
#endif
