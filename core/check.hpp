#pragma once

/// RGBDLAB_CHECK(cond, message): an always-on invariant check for broken internal invariants.
/// It prints file:line and the message, then aborts. Invalid user input throws instead.

#include <cstdio>
#include <cstdlib>

#define RGBDLAB_CHECK(cond, message)                                                             \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", __FILE__, __LINE__, #cond, message); \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)
