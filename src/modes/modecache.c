/* modecache.c - the per-process LRU cache of modal eigensets (modecache.h).
 *
 * An entry is (kind, key bytes, set, last use).  The key is the byte image of every
 * parameter the create function reads, appended field by field (no struct padding can
 * enter it), followed by the mode count; lookups compare it with memcmp, i.e. bitwise
 * equality of the doubles.  The capacity is small (a sweep varies one parameter set at a
 * time), so lookups are a linear scan. */
#include "modes/modecache.h"

#include <stdlib.h>
#include <string.h>

enum { MC_FLEX, MC_CABLE, MC_AXIAL };

/* Tripwires: a new field in a parameter struct must be added to its key below. */
_Static_assert(sizeof(bp_flex_params) == 6 * sizeof(double) + 4 * sizeof(int),
               "bp_flex_params changed: update flex_key");
_Static_assert(sizeof(bp_cable_params) == 6 * sizeof(double),
               "bp_cable_params changed: update the cable key");
_Static_assert(sizeof(bp_axial_params) == 10 * sizeof(double),
               "bp_axial_params changed: update the axial key");

#define KEY_MAX 128

typedef struct {
    int kind, len;
    unsigned char key[KEY_MAX];
} mc_key;

typedef struct {
    mc_key k;
    void *set;
    unsigned long last_use;
} mc_entry;

struct bp_modecache {
    int capacity, n;
    unsigned long clock;
    mc_entry *e;
    bp_modecache_stats st;
};

static void key_put(mc_key *k, const void *v, size_t len)
{
    if (k->len + (int)len <= KEY_MAX)
        memcpy(k->key + k->len, v, len);
    k->len += (int)len;            /* an overlong key (not possible here) never matches */
}
#define KEY_D(k, x) do { double v_ = (x); key_put((k), &v_, sizeof v_); } while (0)
#define KEY_I(k, x) do { int v_ = (x); key_put((k), &v_, sizeof v_); } while (0)

static void drop(int kind, void *set)
{
    switch (kind) {
    case MC_FLEX: bp_flexmodes_free(set); break;
    case MC_CABLE: bp_cablemodes_free(set); break;
    default: bp_axialmodes_free(set); break;
    }
}

static void *take(int kind, void *set)
{
    switch (kind) {
    case MC_FLEX: return bp_flexmodes_ref(set);
    case MC_CABLE: return bp_cablemodes_ref(set);
    default: return bp_axialmodes_ref(set);
    }
}

bp_modecache *bp_modecache_new(int capacity)
{
    if (capacity <= 0)
        capacity = BP_MODECACHE_DEFAULT_CAPACITY;
    bp_modecache *mc = calloc(1, sizeof *mc);
    if (!mc)
        return NULL;
    mc->e = calloc((size_t)capacity, sizeof *mc->e);
    if (!mc->e) {
        free(mc);
        return NULL;
    }
    mc->capacity = capacity;
    mc->st.capacity = capacity;
    return mc;
}

void bp_modecache_free(bp_modecache *mc)
{
    if (!mc)
        return;
    for (int i = 0; i < mc->n; ++i)
        drop(mc->e[i].k.kind, mc->e[i].set);
    free(mc->e);
    free(mc);
}

void bp_modecache_get_stats(const bp_modecache *mc, bp_modecache_stats *st)
{
    if (!mc) {
        memset(st, 0, sizeof *st);
        return;
    }
    *st = mc->st;
    st->entries = mc->n;
}

/* A new reference to the cached set of key k, or NULL. */
static void *lookup(bp_modecache *mc, const mc_key *k)
{
    if (k->len > KEY_MAX)
        return NULL;
    for (int i = 0; i < mc->n; ++i) {
        mc_entry *e = &mc->e[i];
        if (e->k.kind == k->kind && e->k.len == k->len &&
            !memcmp(e->k.key, k->key, (size_t)k->len)) {
            e->last_use = ++mc->clock;
            mc->st.hits++;
            return take(k->kind, e->set);
        }
    }
    return NULL;
}

/* Keep `set` under key k: the cache takes its own reference (the caller keeps its). */
static void insert(bp_modecache *mc, const mc_key *k, void *set)
{
    if (k->len > KEY_MAX)
        return;
    int slot = mc->n;
    if (mc->n == mc->capacity) {
        slot = 0;
        for (int i = 1; i < mc->n; ++i)
            if (mc->e[i].last_use < mc->e[slot].last_use)
                slot = i;
        drop(mc->e[slot].k.kind, mc->e[slot].set);
        mc->st.evictions++;
    } else {
        mc->n++;
    }
    mc->e[slot] = (mc_entry){.k = *k, .set = take(k->kind, set), .last_use = ++mc->clock};
}

static void flex_key(mc_key *k, const bp_flex_params *p, int n)
{
    memset(k, 0, sizeof *k);
    k->kind = MC_FLEX;
    KEY_D(k, p->EI_Nm2);
    KEY_D(k, p->length_m);
    KEY_D(k, p->mass_per_length_kg_m);
    KEY_D(k, p->mass_kg);
    KEY_D(k, p->cable_length_m);
    KEY_D(k, p->g_m_s2);
    KEY_I(k, p->pendulum);
    KEY_I(k, p->gravity);
    KEY_I(k, p->tip_weight);
    KEY_I(k, n);
}

/* After a miss: count it, and cache the set the create function just made (rc == 0). */
static int settle_miss(bp_modecache *mc, const mc_key *k, int rc, void *set)
{
    mc->st.misses++;
    if (rc)
        mc->st.failures++;
    else
        insert(mc, k, set);
    return rc;
}

int bp_modecache_flex(bp_modecache *mc, const bp_flex_params *p, int n, bp_flexmodes **out)
{
    *out = NULL;
    if (!mc || !p)
        return bp_flexmodes_create(p, n, out);
    mc_key k;
    flex_key(&k, p, n);
    if ((*out = lookup(mc, &k)))
        return 0;
    int rc = bp_flexmodes_create(p, n, out);
    return settle_miss(mc, &k, rc, *out);
}

int bp_modecache_flex_nd(bp_modecache *mc, double kappa_o, double mu_r, int n,
                         bp_flexmodes **out)
{
    bp_flex_params p;
    *out = NULL;
    if (bp_flex_params_nd(kappa_o, mu_r, &p))
        return -1;
    return bp_modecache_flex(mc, &p, n, out);
}

int bp_modecache_cable(bp_modecache *mc, const bp_cable_params *p, int n, bp_cablemodes **out)
{
    *out = NULL;
    if (!mc || !p)
        return bp_cablemodes_create(p, n, out);
    mc_key k;
    memset(&k, 0, sizeof k);
    k.kind = MC_CABLE;
    KEY_D(&k, p->EA_N);
    KEY_D(&k, p->density_kg_m3);
    KEY_D(&k, p->area_m2);
    KEY_D(&k, p->length_m);
    KEY_D(&k, p->mass_kg);
    KEY_I(&k, p->paper_projection);
    KEY_I(&k, n);
    if ((*out = lookup(mc, &k)))
        return 0;
    int rc = bp_cablemodes_create(p, n, out);
    return settle_miss(mc, &k, rc, *out);
}

int bp_modecache_axial(bp_modecache *mc, const bp_axial_params *p, int n, bp_axialmodes **out)
{
    *out = NULL;
    if (!mc || !p)
        return bp_axialmodes_create(p, n, out);
    mc_key k;
    memset(&k, 0, sizeof k);
    k.kind = MC_AXIAL;
    KEY_D(&k, p->bar_E_Pa);
    KEY_D(&k, p->bar_density_kg_m3);
    KEY_D(&k, p->bar_mass_per_length_kg_m);
    KEY_D(&k, p->bar_length_m);
    KEY_D(&k, p->cable_EA_N);
    KEY_D(&k, p->cable_density_kg_m3);
    KEY_D(&k, p->cable_area_m2);
    KEY_D(&k, p->cable_length_m);
    KEY_D(&k, p->mass_kg);
    KEY_I(&k, p->paper_projection);
    KEY_I(&k, n);
    if ((*out = lookup(mc, &k)))
        return 0;
    int rc = bp_axialmodes_create(p, n, out);
    return settle_miss(mc, &k, rc, *out);
}
