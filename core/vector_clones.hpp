#pragma once

/// RGBDLAB_VECTOR_CLONES compiles a hot loop twice, for AVX2 and for the x86-64 baseline (SSE2),
/// and the loader picks the one the CPU runs (GCC's function multi-versioning: an ifunc resolved
/// once). Put it before a function's return type, or after a lambda's parameter list:
///
///     RGBDLAB_VECTOR_CLONES void Scale(float* x, int n);
///     [&](int begin, int end) RGBDLAB_VECTOR_CLONES { ... }
///
/// What GCC vectorises then runs eight floats (four doubles) at a time instead of four (two).
/// AVX2 without FMA: no multiply-add is fused, every operation rounds as the baseline's does, so
/// both give the same bits and results do not depend on the machine. The functions a clone calls
/// run in their own compilation unless inlined: clone those too where they are hot. Clones are
/// named by instruction set: an "arch=" clone is chosen by CPU model, not by what the CPU runs.
/// Elsewhere (another compiler or architecture), or built with -DRGBDLAB_VECTOR_CLONES=OFF, it
/// expands to nothing.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(RGBDLAB_NO_VECTOR_CLONES)
#define RGBDLAB_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RGBDLAB_VECTOR_CLONES
#endif

/// A helper of a clone, inlined into it (GCC does not inline a baseline function into a clone by
/// itself), so that it is compiled for the clone's instruction set.
#define RGBDLAB_INLINE_IN_CLONES [[gnu::always_inline]] inline
