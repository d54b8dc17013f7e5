/*
 * numpy's random stream reproduced from the published algorithms (see numpy_random.h):
 *
 * SeedSequence (M. O'Neill's seed_seq design as numpy documents it): the entropy (the seed as 32-bit
 * words, least significant first; 0 is one word 0), padded with zeros to the pool size 4 when a spawn
 * key follows, then the spawn key's words, is hashed into a pool of four 32-bit words (hashmix with
 * the multiplier sequence from INIT_A, then every word mixed into every other); generate_state hashes
 * the pool, cycled, with the sequence from INIT_B, and two 32-bit words make one 64-bit word (low first).
 *
 * PCG64 (O'Neill's PCG XSL RR 128/64): 128-bit LCG state' = state * M + inc; seeding with (s, q):
 * inc = 2 q + 1, state = 0, advance, state += s, advance; output of the advanced state: the xor of its
 * halves rotated right by its top 6 bits.  From generate_state's words w: s = (w0, w1), q = (w2, w3)
 * as (high, low).
 *
 * standard_normal: numpy's 256-layer ziggurat (Marsaglia and Tsang), tables in ziggurat_tables.h
 * (generated at build time by fosusp_fmu/packaging/ziggurat_tables.py): a raw word gives the layer
 * (its low 8 bits), the sign (bit 8) and a 52-bit magnitude (bits 9..60); the magnitude times the
 * layer width is taken when below the layer's threshold, else the base layer's tail or a wedge test.
 */
#include <math.h>

#include "numpy_random.h"
#include "ziggurat_tables.h"

#define POOL_SIZE 4
#define INIT_A 0x43b0d7e5u
#define MULT_A 0x931e8875u
#define INIT_B 0x8b51f9ddu
#define MULT_B 0x58f38dedu
#define MIX_MULT_L 0xca01f9ddu
#define MIX_MULT_R 0x4973f715u
#define XSHIFT 16

static uint32_t hashmix(uint32_t value, uint32_t *hash_const)
{
    value ^= *hash_const;
    *hash_const *= MULT_A;
    value *= *hash_const;
    value ^= value >> XSHIFT;
    return value;
}

static uint32_t mix(uint32_t x, uint32_t y)
{
    uint32_t result = MIX_MULT_L * x - MIX_MULT_R * y;
    return result ^ (result >> XSHIFT);
}

void seed_sequence_state(uint64_t seed, int child, uint64_t words[4])
{
    uint32_t entropy[POOL_SIZE + 1] = {0};
    int n = 0;
    uint32_t pool[POOL_SIZE], hash_const = INIT_A;
    entropy[n++] = (uint32_t)seed;
    if (seed >> 32)
        entropy[n++] = (uint32_t)(seed >> 32);
    if (child >= 0) {
        n = POOL_SIZE;                       /* zero padding to the pool size before the spawn key */
        entropy[n++] = (uint32_t)child;
    }
    for (int i = 0; i < POOL_SIZE; i++)
        pool[i] = hashmix(i < n ? entropy[i] : 0u, &hash_const);
    for (int src = 0; src < POOL_SIZE; src++)
        for (int dst = 0; dst < POOL_SIZE; dst++)
            if (src != dst)
                pool[dst] = mix(pool[dst], hashmix(pool[src], &hash_const));
    for (int src = POOL_SIZE; src < n; src++)
        for (int dst = 0; dst < POOL_SIZE; dst++)
            pool[dst] = mix(pool[dst], hashmix(entropy[src], &hash_const));
    hash_const = INIT_B;
    uint32_t state[2 * 4];
    for (int i = 0; i < 2 * 4; i++) {
        uint32_t value = pool[i % POOL_SIZE] ^ hash_const;
        hash_const *= MULT_B;
        value *= hash_const;
        state[i] = value ^ (value >> XSHIFT);
    }
    for (int i = 0; i < 4; i++)
        words[i] = (uint64_t)state[2 * i] | ((uint64_t)state[2 * i + 1] << 32);
}

/* (hi, lo) = a * b for 64-bit a, b, from 32-bit halves (no compiler 128-bit type needed). */
static void mul_64x64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
    uint64_t a_lo = (uint32_t)a, a_hi = a >> 32, b_lo = (uint32_t)b, b_hi = b >> 32;
    uint64_t ll = a_lo * b_lo, lh = a_lo * b_hi, hl = a_hi * b_lo, hh = a_hi * b_hi;
    uint64_t middle = (ll >> 32) + (uint32_t)lh + (uint32_t)hl;
    *lo = (middle << 32) | (uint32_t)ll;
    *hi = hh + (lh >> 32) + (hl >> 32) + (middle >> 32);
}

#define PCG_MULT_HI 0x2360ed051fc65da4u
#define PCG_MULT_LO 0x4385df649fccf645u

/* state = state * M + inc (mod 2^128) */
static void pcg64_step(pcg64_t *rng)
{
    uint64_t hi, lo;
    mul_64x64(rng->state_lo, PCG_MULT_LO, &hi, &lo);
    hi += rng->state_hi * PCG_MULT_LO + rng->state_lo * PCG_MULT_HI;
    uint64_t new_lo = lo + rng->inc_lo;
    rng->state_hi = hi + rng->inc_hi + (new_lo < lo);
    rng->state_lo = new_lo;
}

void pcg64_from_seed_sequence(pcg64_t *rng, uint64_t seed, int child)
{
    uint64_t w[4];
    seed_sequence_state(seed, child, w);
    rng->inc_hi = (w[2] << 1) | (w[3] >> 63);
    rng->inc_lo = (w[3] << 1) | 1u;
    rng->state_hi = rng->state_lo = 0;
    pcg64_step(rng);
    uint64_t lo = rng->state_lo + w[1];
    rng->state_hi += w[0] + (lo < w[1]);
    rng->state_lo = lo;
    pcg64_step(rng);
}

uint64_t pcg64_next64(pcg64_t *rng)
{
    pcg64_step(rng);
    uint64_t xored = rng->state_hi ^ rng->state_lo;
    unsigned rot = (unsigned)(rng->state_hi >> 58);
    return (xored >> rot) | (xored << ((64u - rot) & 63u));
}

double pcg64_next_double(pcg64_t *rng)
{
    return (double)(pcg64_next64(rng) >> 11) * (1.0 / 9007199254740992.0);
}

double pcg64_standard_normal(pcg64_t *rng)
{
    for (;;) {
        uint64_t r = pcg64_next64(rng);
        int layer = (int)(r & 0xff);
        r >>= 8;
        int negative = (int)(r & 1u);
        uint64_t magnitude = (r >> 1) & 0x000fffffffffffffu;
        double x = (double)magnitude * ziggurat_w[layer];
        if (negative)
            x = -x;
        if (magnitude < ziggurat_k[layer])
            return x;                        /* inside the layer's rectangle: most draws */
        if (layer == 0) {
            /* the tail beyond r, by Marsaglia's exponential rejection (1 - U avoids log(0)) */
            for (;;) {
                double xx = -ZIGGURAT_INV_R * log1p(-pcg64_next_double(rng));
                double yy = -log1p(-pcg64_next_double(rng));
                if (yy + yy > xx * xx)
                    return ((magnitude >> 8) & 1u) ? -(ZIGGURAT_R + xx) : ZIGGURAT_R + xx;
            }
        }
        /* the wedge between the layer's rectangle and the density */
        if ((ziggurat_f[layer - 1] - ziggurat_f[layer]) * pcg64_next_double(rng) + ziggurat_f[layer]
            < exp(-0.5 * x * x))
            return x;
    }
}
