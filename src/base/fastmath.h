/* Elementary functions for the right-hand side without a libm call: a cube root, cos(pi s) on
 * [0, 1], e^u near 0 and sin and cos together, each within a few units in the last place of libm's (tests/test_fastmath
 * checks them against libm over their ranges). */
#ifndef BMC_FASTMATH_H
#define BMC_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The cube root: x = 2^(3q + r) m with m in [1, 2); a degree-5 Chebyshev fit of cbrt(m) (within
 * 1.8e-6), times 2^(r/3) and 2^q, then one Halley step y + y (x - y^3) / (2y^3 + x), which cubes
 * the relative error. Positive normal numbers only; anything else goes to libm. */
static inline double
bmc_cbrt(double x)
{
	static const double cbrt2r[3] = { 1.0, 1.2599210498948731648, 1.5874010519681994748 };
	uint64_t b, t, q;
	double m, u, u2, y, y3;

	if (!(x > 0x1p-900 && x < 0x1p900))
		return cbrt(x);
	memcpy(&b, &x, sizeof b);
	t = (b >> 52) + 2046; /* the biased exponent + 2046 = 3q + r, q the root's biased exponent */
	q = t / 3;
	b = (b & UINT64_C(0x000fffffffffffff)) | UINT64_C(0x3ff0000000000000);
	memcpy(&m, &b, sizeof m);
	u = 2.0 * m - 3.0;
	u2 = u * u;
	y = (1.1447129481629714 + 0.12719082281226604 * u) +
	    u2 * ((-0.014109073670682443 + 0.0026107903428057209 * u) +
		  u2 * (-0.00064194817137982107 + 0.00015852979140706935 * u));
	b = q << 52;
	memcpy(&m, &b, sizeof m);
	y *= cbrt2r[t - 3 * q] * m;
	y3 = y * y * y;
	return y + y * ((x - y3) / (2.0 * y3 + x));
}

/* cos(pi s) for s in [0, 1] (clamped there): -sin(pi (s - 1/2)), the Taylor series of the sine to
 * the 21st power, whose first left-out term is below 1.3e-18 on |pi (s - 1/2)| <= pi/2; its
 * polynomial in p^2 in Estrin's scheme (pairs, then powers p^4 and p^8), a third of Horner's chain. */
static inline double
bmc_cospi01(double s)
{
	double p, p2, p4, p8;

	if (!(s >= 0.0))
		s = 0.0;
	if (s > 1.0)
		s = 1.0;
	p = 3.14159265358979323846 * (s - 0.5);
	p2 = p * p;
	p4 = p2 * p2;
	p8 = p4 * p4;
	return -p * (((1.0 - 1.0 / 6 * p2) + p4 * (1.0 / 120 - 1.0 / 5040 * p2)) +
		     p8 * (((1.0 / 362880 - 1.0 / 39916800 * p2) +
			    p4 * (1.0 / 6227020800.0 - 1.0 / 1307674368000.0 * p2)) +
			   p8 * ((1.0 / 355687428096000.0 - 1.0 / 121645100408832000.0 * p2) +
				 p4 * (1.0 / 51090942171709440000.0))));
}

/* e^u for |u| <= 1/4 by its Taylor series to the 12th power (the first left-out term is below
 * 2.5e-18 there); libm's exp elsewhere. */
static inline double
bmc_exp_small(double u)
{
	if (!(u >= -0.25 && u <= 0.25))
		return exp(u);
	return 1.0 + u * (1.0 + u * (1.0 / 2 + u * (1.0 / 6 + u * (1.0 / 24 + u * (1.0 / 120 +
	       u * (1.0 / 720 + u * (1.0 / 5040 + u * (1.0 / 40320 + u * (1.0 / 362880 +
	       u * (1.0 / 3628800 + u * (1.0 / 39916800 + u * (1.0 / 479001600))))))))))));
}

/* sin x and cos x for |x| < 1e5 (libm's sincos beyond): x = k pi/2 + r with pi/2 in three parts
 * of 33, 33 and 53 bits (k pi/2 is exact in the first two for |k| < 2^20), |r| <= pi/4, the Taylor
 * series of sin r to the 15th power and of cos r to the 16th (first left-out terms below 5e-17
 * and 2e-18) in Estrin's scheme, then the quadrant. */
static inline void
bmc_sincos(double x, double *s, double *c)
{
	double k, r, r2, r4, r8, sr, cr;
	long q;

	if (!(x > -1e5 && x < 1e5)) {
		*s = sin(x);
		*c = cos(x);
		return;
	}
	k = nearbyint(x * 0.63661977236758134308);
	r = ((x - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) -
	    k * 2.02226624879595063154e-21;
	r2 = r * r;
	r4 = r2 * r2;
	r8 = r4 * r4;
	sr = r * (((1.0 - 1.0 / 6 * r2) + r4 * (1.0 / 120 - 1.0 / 5040 * r2)) +
		  r8 * ((1.0 / 362880 - 1.0 / 39916800 * r2) +
			r4 * (1.0 / 6227020800.0 - 1.0 / 1307674368000.0 * r2)));
	cr = ((1.0 - 0.5 * r2) + r4 * (1.0 / 24 - 1.0 / 720 * r2)) +
	     r8 * (((1.0 / 40320 - 1.0 / 3628800 * r2) + r4 * (1.0 / 479001600 - 1.0 / 87178291200.0 * r2)) +
		   r8 * (1.0 / 20922789888000.0));
	q = (long)k & 3;
	*s = q == 0 ? sr : q == 1 ? cr : q == 2 ? -sr : -cr;
	*c = q == 0 ? cr : q == 1 ? -sr : q == 2 ? -cr : sr;
}

#endif
