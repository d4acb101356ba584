/* internal.h: every private header of the library, for white-box tests (the library's own
 * files include the private header of their layer, and the build lets each layer see only
 * its own and those below it). */
#ifndef MICROLIFT_INTERNAL_H
#define MICROLIFT_INTERNAL_H

#include "analyses/internal_analyses.h"
#include "core/internal_core.h"
#include "io/internal_io.h"
#include "microlift.h"

#endif
