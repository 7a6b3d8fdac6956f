// Force-included into the UBSan build of a generated controller: counts
// saturations per declared site and traps on a narrowing that would wrap.
#pragma once

#include <stdint.h>

extern unsigned long upright_saturations[32];
void upright_narrowing_overflow(long long value);

#define UPRIGHT_SATURATED(site) (++upright_saturations[(site)])
#define UPRIGHT_CHECK_NARROWING(x) \
  ((x) > INT32_MAX || (x) < INT32_MIN ? upright_narrowing_overflow((long long)(x)) : (void)0)
