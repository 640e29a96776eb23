/* series.h - cancellation-free evaluation of the elementary integrals of the sin/cos mode
 * shapes (int sin^2, int r sin, int r cos over one member): each closed form cancels for a
 * small phase, where its Taylor series is summed instead.  Used by cablemodes.c and
 * axialmodes.c for the generalised masses N_jj and the static-load projections N_bj. */
#ifndef BPSIM_SERIES_H
#define BPSIM_SERIES_H

/* 1 - sin(y)/y, so that int_0^l sin^2(k r) dr = (l/2) bp_one_minus_sinc(2 k l, sin 2 k l).
 * sin_y is sin(y) as the caller knows it (it may be more accurate than sin() of a rounded
 * y) and is used only for |y| >= 1; below, the series y^2/6 - y^4/120 + ... is summed (to a
 * relative 1e-18, at most 30 terms), so the result keeps full relative accuracy as y -> 0.
 * Even in y; y = 0 gives 0. */
double bp_one_minus_sinc(double y, double sin_y);

/* (sin x - x cos x)/x^2, so that int_0^l r sin(k r) dr = l^2 bp_sin_minus_xcos_over_x2(k l,
 * sin k l, cos k l).  sin_x, cos_x are sin(x), cos(x) as the caller knows them, used only for
 * |x| >= 0.5; below, the series sum_{n>=1} (-1)^(n+1) 2n x^(2n-1)/(2n+1)! = x/3 - x^3/30 +
 * x^5/840 - ... is summed (to a relative 1e-18, at most 30 terms), so the result keeps full
 * relative accuracy as x -> 0 (above 0.5 the closed form loses at most a factor ~3/x^2 = 12
 * to cancellation).  Odd in x; x = 0 gives 0. */
double bp_sin_minus_xcos_over_x2(double x, double sin_x, double cos_x);

/* (x sin x - (1 - cos x))/x^2, so that int_0^l r cos(k r) dr = l^2 bp_xsin_minus_omc_over_x2(
 * k l, sin k l, 1 - cos k l).  omc_x = 1 - cos(x) is passed by the caller, who can form it
 * without cancellation (e.g. 2 sin^2(x/2)); sin_x and omc_x are used only for |x| >= 0.5;
 * below, the series sum_{n>=1} (-1)^(n+1) (2n-1) x^(2n-2)/(2n)! = 1/2 - x^2/8 + x^4/144 - ...
 * is summed (to a relative 1e-18, at most 30 terms).  Even in x; x = 0 gives 1/2. */
double bp_xsin_minus_omc_over_x2(double x, double sin_x, double omc_x);

#endif
