#pragma once

/// RGBDLAB_VECTOR_CLONES compiles a hot loop three times, for x86-64-v4 (AVX-512 F, BW, CD, DQ and
/// VL), for AVX2 and for the x86-64 baseline (SSE2), and the loader picks the best one the CPU runs
/// (GCC's function multi-versioning: an ifunc resolved once, by the CPU's feature bits). Put it
/// before a function's return type, or after a lambda's parameter list:
///
///     RGBDLAB_VECTOR_CLONES void Scale(float* x, int n);
///     [&](int begin, int end) RGBDLAB_VECTOR_CLONES { ... }
///
/// What GCC vectorises then runs sixteen floats (eight doubles) at a time with AVX-512, eight
/// (four) with AVX2, four (two) on the baseline; AVX-512 also multiplies 64-bit integers, which
/// the random number generators' mixing needs and AVX2 lacks. No multiply-add is fused (the
/// build passes -ffp-contract=off: x86-64-v4 has FMA), every operation rounds as the baseline's
/// does, so all clones give the same bits and results do not depend on the machine. The functions
/// a clone calls run in their own compilation unless inlined: clone those too where they are
/// hot. The ISA levels (x86-64-v4) are chosen by feature bits; other "arch=" names (a CPU model)
/// would be chosen by CPU model, not by what the CPU runs.
/// Elsewhere (another compiler or architecture), or built with -DRGBDLAB_VECTOR_CLONES=OFF, it
/// expands to nothing.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(RGBDLAB_NO_VECTOR_CLONES)
#define RGBDLAB_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define RGBDLAB_VECTOR_CLONES
#endif

/// A helper of a clone, inlined into it (GCC does not inline a baseline function into a clone by
/// itself), so that it is compiled for the clone's instruction set.
#define RGBDLAB_INLINE_IN_CLONES [[gnu::always_inline]] inline
