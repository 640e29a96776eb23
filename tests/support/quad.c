/* quad.c - see quad.h. */
#include "support/quad.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

quad_gl_rule quad_gl_rule_make(void)
{
    quad_gl_rule g;
    for (int i = 0; i < QUAD_GL_N; i++) {
        double z = cos(M_PI * (i + 0.75) / (QUAD_GL_N + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = 0.0;
            for (int k = 1; k <= QUAD_GL_N; k++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
            }
            dp = QUAD_GL_N * (z * p0 - p1) / (z * z - 1.0);
            double dz = p0 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        g.x[i] = z;
        g.w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    return g;
}

void quad_composite(double L, int panels, double *r, double *w)
{
    const quad_gl_rule g = quad_gl_rule_make();
    double h = L / panels;
    for (int p = 0; p < panels; p++)
        for (int i = 0; i < QUAD_GL_N; i++) {
            r[p * QUAD_GL_N + i] = h * (p + 0.5 + 0.5 * g.x[i]);
            w[p * QUAD_GL_N + i] = 0.5 * h * g.w[i];
        }
}
