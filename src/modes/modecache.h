/* modecache.h - a small per-process cache of modal eigensets (flexural, cable, axial) for
 * processes that build many models (sweep workers, MPI compute ranks; docs/batch.md,
 * throughput).  A set is keyed by exactly what its create function depends on: every
 * field of its parameter struct, compared bitwise (so 0.0 and -0.0 are different keys, as
 * are two doubles one ulp apart), and the mode count.  A hit returns the very set a miss
 * would have computed, so a cached model is bit-for-bit the uncached one.
 *
 * Ownership: the sets are reference counted (bp_flexmodes_ref / bp_flexmodes_free and the
 * cable / axial equivalents).  The cache holds one reference to each entry; every get
 * returns a NEW reference that the caller (a model) drops with the usual free function,
 * exactly as if it had created the set itself.  Eviction (least recently used, beyond the
 * capacity) and bp_modecache_free drop only the cache's reference, so a set outlives the
 * cache as long as a model uses it.  Not thread-safe (one cache per process). */
#ifndef BPSIM_MODECACHE_H
#define BPSIM_MODECACHE_H

#include "modes/axialmodes.h"
#include "modes/cablemodes.h"
#include "modes/flexmodes.h"

#define BP_MODECACHE_DEFAULT_CAPACITY 8

typedef struct bp_modecache bp_modecache;

typedef struct {
    long hits, misses, evictions, failures;   /* failures: create refused (not cached) */
    int entries, capacity;
} bp_modecache_stats;

/* capacity <= 0: BP_MODECACHE_DEFAULT_CAPACITY.  NULL when out of memory. */
bp_modecache *bp_modecache_new(int capacity);
/* Drops the cache's references (sets still used by models stay alive). */
void bp_modecache_free(bp_modecache *mc);

/* The first n modes for p: a new reference to a cached set, or a set computed by
 * bp_flexmodes_create (then cached).  mc == NULL: plain bp_flexmodes_create.  Returns
 * what the create function returns (0 on success; *out NULL on failure). */
int bp_modecache_flex(bp_modecache *mc, const bp_flex_params *p, int n, bp_flexmodes **out);
/* Nondimensional set, as bp_flexmodes_create_nd (same parameters, same key). */
int bp_modecache_flex_nd(bp_modecache *mc, double kappa_o, double mu_r, int n,
                         bp_flexmodes **out);
int bp_modecache_cable(bp_modecache *mc, const bp_cable_params *p, int n, bp_cablemodes **out);
int bp_modecache_axial(bp_modecache *mc, const bp_axial_params *p, int n, bp_axialmodes **out);

void bp_modecache_get_stats(const bp_modecache *mc, bp_modecache_stats *st);

#endif
