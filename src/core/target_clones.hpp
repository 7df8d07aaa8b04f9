// DEMCRETE_TARGET_CLONES: one variant of a hot kernel per instruction set
// (baseline x86-64, AVX2, AVX-512), picked by the loader from the processor
// (GCC function multi-versioning), so that the default build runs anywhere and
// still vectorises wide where it can. Off under the sanitizers and elsewhere.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define DEMCRETE_TARGET_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define DEMCRETE_TARGET_CLONES
#endif
