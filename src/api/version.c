/* version.c - the versions of bpsim and of the libraries it runs on (bpsim.h). */
#include <klu.h>
#include <stdio.h>
#include <string.h>
#include <sundials/sundials_version.h>

#include "bpsim/bpsim.h"

/* OpenBLAS's own report ("OpenBLAS 0.3.21 DYNAMIC_ARCH ..."); declared here because the
 * cblas.h on the include path may be another implementation's. */
char *openblas_get_config(void);

const char *bpsim_version(void) { return BPSIM_VERSION; }

bpsim_status bpsim_version_info(char *buf, size_t len)
{
    if (!buf || !len)
        return BPSIM_ERR_USAGE;
    char sundials[64] = "unknown";
    if (SUNDIALSGetVersion(sundials, (int)sizeof sundials))
        snprintf(sundials, sizeof sundials, "unknown");
    const char *blas = openblas_get_config();
    int n = snprintf(buf, len, "bpsim %s; SUNDIALS %s; KLU %d.%d.%d; %s", BPSIM_VERSION,
                     sundials, KLU_MAIN_VERSION, KLU_SUB_VERSION, KLU_SUBSUB_VERSION,
                     blas ? blas : "OpenBLAS (version unknown)");
    return n < 0 || (size_t)n >= len ? BPSIM_ERR_USAGE : BPSIM_OK;
}
