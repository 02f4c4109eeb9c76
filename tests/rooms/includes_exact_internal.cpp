// Another room (here: none, as the CLI or the viewer would be) including the exact core's
// internal kernel: it must not compile (CMakeLists.txt, ctest Rooms.*), with a line that says why.
#include "geometry/exact/internal/kernel.h"

int main() { return 0; }
