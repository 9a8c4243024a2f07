// A file that breaks the layering on purpose: the layering test hands it to
// cmake/check_layering.cmake as if it sat in sim_server/fdm/ (a plain
// folder), and the check must refuse it. Never compiled.
#include <dds/dds.h>

double thrust_N() { return 0.0; }
