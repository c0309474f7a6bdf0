/* The context the unit tests run requests with: two threads, so that a
 * time-domain sweep runs in parallel (its results do not depend on the
 * count, ftmd.h). */
#ifndef FTMD_TEST_CONTEXT_H
#define FTMD_TEST_CONTEXT_H

#include "api.h"

static const fapi_context test_context = {.threads = 2};

#endif
