// DEMCRETE_TARGET_CLONES: one variant of a hot kernel per instruction set
// (baseline x86-64, AVX2, AVX-512), picked by the loader from the processor
// (GCC function multi-versioning), so that the default build runs anywhere and
// still vectorises wide where it can. Off under the sanitizers and elsewhere,
// and in a DEMCRETE_NATIVE build (-march=native), which is compiled for one
// processor anyway: there, a kernel's helpers (its lambdas) carry the native
// target, which is not a subset of "arch=x86-64-v3" or "-v4", so GCC cannot
// inline them into the clones, and the calls left in the loop would stop it
// from being vectorised (docs/performance.md, The native build).
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(DEMCRETE_NATIVE_BUILD)
#define DEMCRETE_TARGET_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define DEMCRETE_TARGET_CLONES
#endif
