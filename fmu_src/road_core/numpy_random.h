/*
 * numpy's default random stream in C: SeedSequence, its spawned children, PCG64 seeded from a sequence,
 * and Generator.standard_normal, reproduced bit for bit from their published algorithms (no numpy code).
 * The road core draws its normals here, so a road is the harness's realisation for the same seed.
 */
#ifndef FOSUSP_NUMPY_RANDOM_H
#define FOSUSP_NUMPY_RANDOM_H
#include <stdint.h>

/* ROAD_API marks what a test build exports (-DROAD_API='__attribute__((visibility("default")))'); in the
 * FMU it is empty and only the FMI functions are visible. */
#ifndef ROAD_API
#define ROAD_API
#endif

/* PCG64's 128-bit state and increment as (high, low) 64-bit halves. */
typedef struct {
    uint64_t state_hi, state_lo, inc_hi, inc_lo;
} pcg64_t;

/* PCG64 seeded like np.random.default_rng(np.random.SeedSequence(seed).spawn(child + 1)[child]):
 * the child of spawn key (child,) of the sequence of entropy seed (child < 0: the sequence itself). */
ROAD_API void pcg64_from_seed_sequence(pcg64_t *rng, uint64_t seed, int child);

/* The four 64-bit words SeedSequence(seed) (spawn key (child,), or none when child < 0) generates with
 * generate_state(4, uint64): what PCG64 is seeded from (exposed for the tests). */
ROAD_API void seed_sequence_state(uint64_t seed, int child, uint64_t words[4]);

/* The next raw 64-bit output (PCG64's XSL-RR of the advanced state), next_double ((raw >> 11) / 2^53)
 * and the next standard normal by numpy's 256-layer ziggurat. */
ROAD_API uint64_t pcg64_next64(pcg64_t *rng);
ROAD_API double pcg64_next_double(pcg64_t *rng);
ROAD_API double pcg64_standard_normal(pcg64_t *rng);

#endif
