/* fuzz_case_file.c - libFuzzer target: the case-file parser and validation.
 *
 * The input bytes are the case file (written to a memfd, nothing added to src/).  It is
 * loaded as `bpsim run` loads it (modes_only = 0) and as `bpsim modes` does
 * (modes_only = 1).  Every input must be accepted or refused with a clean error
 * (common.c); an accepted case must satisfy what the models rely on; a case accepted by
 * `modes` must give a finite, ascending eigenset or be refused. */
#include "common.c"

static int bp_fuzz_case_file_one(const uint8_t *data, size_t size)
{
    if (size > 65536)
        return 0;
    char path[256];
    int is_tmp;
    int fd = bp_fuzz_file(data, size, path, sizeof path, &is_tmp);
    if (fd < 0)
        return 0;
    for (int modes_only = 0; modes_only <= 1; ++modes_only) {
        bp_case c;
        bp_case_error err;
        int rc = bp_case_load(path, 0, NULL, modes_only, &c, &err);
        if (bp_fuzz_verbose())
            fprintf(stderr, "bp_case_load(modes_only = %d) = %d\n", modes_only, rc);
        if (rc) {
            bp_fuzz_check_error(rc, &err, "bp_case_load");
            continue;
        }
        bp_fuzz_check_case(&c, modes_only);
        /* the summary echo of an accepted case */
        free(bp_fuzz_echo(&c));
        if (modes_only)
            bp_fuzz_check_flexmodes(&c, c.flex_modes < 12 ? c.flex_modes : 12);
    }
    bp_fuzz_file_close(fd, path, is_tmp);
    return 0;
}

BP_FUZZ_ENTRY(bp_fuzz_case_file_one)
