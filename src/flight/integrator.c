/* The flight's integrator: an embedded Dormand-Prince 5(4) pair (FSAL), PI step control, and the
 * cubic Hermite dense output that locates events and places track points inside a step.
 *
 * The film's thermal time constant (3-6 s low in the ascent, where only the inflated bubble's film
 * takes the heat, ~24 s at float) would hold an explicit scheme at its stability limit, about 3.3
 * time constants a step; below 30 s the film leaves the state for its quasi-steady value
 * (dynamics.c) and the step is set by accuracy: the ascent's steps reach max_step_s, the float's
 * (50-120 s) are held by vz and z, the underdamped vertical oscillation. Only the step's end
 * solves that film's balance; the stages inside take it from the step start's linear model
 * (inner), and the error estimate, which compares the end with them, holds the model to the
 * tolerance. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "base/cause.h"
#include "base/constants.h"
#include "flight/flight.h"
#include "flight/flight_int.h"
#include "weather/weather.h"

/* Error scales (see bmc_flight_error_scales) */
#define SCALE_TGAS_K 30.0
#define SCALE_TFILM_K 30.0
#define SCALE_VZ_MS 10.0 /* vz at float is held by the zero-pressure restoring; measured: 1 m/s
			  * costs 15% more evaluations for 19 -> 13 m median landing error */
#define SCALE_V_MS 1.0

/* Dormand-Prince 5(4) coefficients (Hairer, Norsett & Wanner, Table 5.2). */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561,
		    A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176,
		    A65 = -5103.0 / 18656;
static const double B1 = 35.0 / 384, B3 = 500.0 / 1113, B4 = 125.0 / 192, B5 = -2187.0 / 6784,
		    B6 = 11.0 / 84;
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200,
		    E6 = 22.0 / 525, E7 = -1.0 / 40;

void
bmc_flight_dense(const struct bmc_flight_step *st, double h, double th, double *out)
{
	double t2 = th * th, t3 = t2 * th;
	double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + th, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
	int i;

	for (i = 0; i < NSTATE; i++)
		out[i] = h00 * st->y[i] + h10 * h * st->f[i] + h01 * st->y1[i] + h11 * h * st->f1[i];
}

double
bmc_flight_dense_k(const struct bmc_flight_step *st, double h, double th, int k)
{
	double t2 = th * th, t3 = t2 * th;

	return (2 * t3 - 3 * t2 + 1) * st->y[k] + (t3 - 2 * t2 + th) * h * st->f[k] +
	       (-2 * t3 + 3 * t2) * st->y1[k] + (t3 - t2) * h * st->f1[k];
}

double
bmc_flight_dense_z(const struct bmc_flight_step *st, double h, double th)
{
	return bmc_flight_dense_k(st, h, th, Z);
}

double
bmc_flight_cross(const struct bmc_flight_step *st, double h, int k, double level)
{
	double a = 0, b = 1, fa = st->y[k] - level, fm;
	int i, n = 16;

	/* Look for an earlier sign change inside the step first (a bump through the level). */
	for (i = 1; i < n; i++) {
		double th = (double)i / n, v = bmc_flight_dense_k(st, h, th, k) - level;

		if ((fa < 0) != (v < 0)) {
			b = th;
			break;
		}
	}
	for (i = 0; i < 60 && (b - a) * fabs(h) > BMC_FLIGHT_EVENT_TOL_S; i++) {
		double mid = 0.5 * (a + b);

		fm = bmc_flight_dense_k(st, h, mid, k) - level;
		if ((fa < 0) != (fm < 0)) {
			b = mid;
		} else {
			a = mid;
			fa = fm;
		}
	}
	return b;
}

double
bmc_flight_cross_z(const struct bmc_flight_step *st, double h, double level)
{
	return bmc_flight_cross(st, h, Z, level);
}

double
bmc_flight_peak_th(const struct bmc_flight_step *st, double h)
{
	const double *y = st->y, *f = st->f, *y1 = st->y1, *f1 = st->f1;
	double th = f[Z] / (f[Z] - f1[Z]);
	int i;

	for (i = 0; i < 3; i++) {
		/* Newton on dz/dth of the Hermite cubic. */
		double t1 = th, e1, e2;

		e1 = (6 * t1 * t1 - 6 * t1) * y[Z] + (3 * t1 * t1 - 4 * t1 + 1) * h * f[Z] +
		     (-6 * t1 * t1 + 6 * t1) * y1[Z] + (3 * t1 * t1 - 2 * t1) * h * f1[Z];
		e2 = (12 * t1 - 6) * y[Z] + (6 * t1 - 4) * h * f[Z] + (-12 * t1 + 6) * y1[Z] +
		     (6 * t1 - 2) * h * f1[Z];
		if (e2 != 0)
			th = t1 - e1 / e2;
		if (th < 0)
			th = 0;
		if (th > 1)
			th = 1;
	}
	return th;
}

int
bmc_flight_dp_step(struct bmc_flight_ctx *c, struct bmc_flight_step *st, double h, double *err)
{
	double k2[NSTATE], k3[NSTATE], k4[NSTATE], k5[NSTATE], k6[NSTATE], yt[NSTATE];
	const double *y = st->y, *f0 = st->f, *sc = st->sc;
	double *y1 = st->y1, *f1 = st->f1, t = st->t;
	struct bmc_flight_aux *ax = &st->ax;
	double s = 0, e;
	int i;

	c->inner = 1;
	for (i = 0; i < NSTATE; i++)
		yt[i] = y[i] + h * A21 * f0[i];
	if (bmc_flight_rhs(c, t + C2 * h, yt, k2, ax))
		goto fail;
	for (i = 0; i < NSTATE; i++)
		yt[i] = y[i] + h * (A31 * f0[i] + A32 * k2[i]);
	if (bmc_flight_rhs(c, t + C3 * h, yt, k3, ax))
		goto fail;
	for (i = 0; i < NSTATE; i++)
		yt[i] = y[i] + h * (A41 * f0[i] + A42 * k2[i] + A43 * k3[i]);
	if (bmc_flight_rhs(c, t + C4 * h, yt, k4, ax))
		goto fail;
	for (i = 0; i < NSTATE; i++)
		yt[i] = y[i] + h * (A51 * f0[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
	if (bmc_flight_rhs(c, t + C5 * h, yt, k5, ax))
		goto fail;
	for (i = 0; i < NSTATE; i++)
		yt[i] = y[i] + h * (A61 * f0[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
	if (bmc_flight_rhs(c, t + h, yt, k6, ax))
		goto fail;
	for (i = 0; i < NSTATE; i++)
		y1[i] = y[i] + h * (B1 * f0[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
	c->inner = 0;
	if (bmc_flight_rhs(c, t + h, y1, f1, ax))
		return -1;
	if (c->film_qs && !c->descent && !c->kinematic)
		y1[TF] = ax->t_film; /* the quasi-steady film at the step's end (events, dense output) */
	for (i = 0; i < NSTATE; i++) {
		if (sc[i] <= 0)
			continue;
		e = h * (E1 * f0[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * f1[i]) / sc[i];
		s += e * e;
	}
	*err = sqrt(s / st->n_act);
	return 0;
fail:
	c->inner = 0;
	return -1;
}

/* Per-component error scales: a tolerance of rtol means about rtol * 1 km in position, rtol * 30 K
 * in temperature, rtol / 10 times the launch gas mass, rtol * 1 m/s in the horizontal and
 * rtol * 10 m/s in the vertical velocity per step (with flight.rtol = 1e-4: 10 cm, 3 mK, 0.1 and
 * 1 mm/s); measured, this keeps the landing within ~20 m (median) of a 1000x tighter run of eq. (8)
 * in full. */
void
bmc_flight_error_scales(const struct bmc_flight_ctx *c, struct bmc_flight_step *st)
{
	double rtol = st->rtol, deg = 1e3 / 111320.0, cl = cos(st->y[LAT] * BMC_PI / 180.0);
	double *sc = st->sc;

	memset(sc, 0, NSTATE * sizeof *sc);
	sc[LAT] = rtol * deg;
	sc[LON] = rtol * deg / (cl > 0.05 ? cl : 0.05);
	sc[Z] = rtol * 1e3;
	st->n_act = 3;
	if (!c->descent && !c->kinematic) {
		sc[TG] = rtol * SCALE_TGAS_K;
		sc[MG] = rtol * 0.1 * st->m0;
		st->n_act += 2;
		if (!c->film_qs) { /* the quasi-steady film is not integrated */
			sc[TF] = rtol * SCALE_TFILM_K;
			st->n_act++;
		}
	}
	if (c->dyn) {
		sc[VX] = sc[VY] = rtol * SCALE_V_MS;
		sc[VZ] = rtol * SCALE_VZ_MS;
		st->n_act += 3;
	}
}

/* The weather failed inside the step: the failure with its explanation. */
static int
left_data(struct bmc_flight_ctx *c, struct bmc_flight_result *res, char **cause)
{
	res->end = c->fail ? c->fail : BMC_END_LEFT_DATA;
	res->final_event = BMC_FEV_LEFT_DATA;
	bmc_weather_explain(c->w, c->fail_lat, c->fail_lon, c->fail_z, c->fail_t, cause);
	return BMC_EFAIL;
}

int
bmc_flight_step_take(struct bmc_flight_ctx *c, struct bmc_flight_step *st, double tstop,
		     struct bmc_flight_hit *hit, struct bmc_flight_result *res, char **cause)
{
	double max_step = c->m->flight.max_step_s, err, fac, hnew, le, lerr;

	if (max_step > 0 && st->h > max_step)
		st->h = max_step;
	if (st->t + st->h > tstop)
		st->h = tstop - st->t;
	if (st->h < 1e-9)
		st->h = 1e-9;

	if (bmc_flight_dp_step(c, st, st->h, &err) != 0) {
		/* Outside the data: shrink first, the step may have overshot the edge far. */
		if (st->h > 1.0) {
			c->fail = 0;
			st->h *= 0.25;
			return BMC_FLIGHT_RETRY;
		}
		return left_data(c, res, cause);
	}
	if (!(err <= 1.0)) {
		res->rejected++;
		fac = isfinite(err) ? 0.9 * pow(err, -0.2) : 0.1;
		st->h *= fac < 0.2 ? 0.2 : fac;
		if (st->h < 1e-6 || ++st->reject_run > 200) {
			res->end = BMC_END_NUMERIC;
			bmc_cause_set(cause, "the integrator could not meet the tolerance at t = %.1f s "
				      "(altitude %.0f m).", st->t, st->y[Z]);
			return BMC_EFAIL;
		}
		return BMC_FLIGHT_RETRY;
	}
	le = err > 0 ? log(err) : 0.0;
	lerr = err > 1e-4 ? le : log(1e-4);
	hnew = st->h * (err > 0 ? 0.9 * exp(0.04 * st->lerrold - 0.17 * le) : 5.0);
	if (hnew > 5 * st->h)
		hnew = 5 * st->h;
	if (st->reject_run > 0 && hnew > st->h)
		hnew = st->h; /* no growth right after a rejection (Hairer & Wanner's DOPRI5) */
	st->reject_run = 0;
	if (hnew < 0.2 * st->h)
		hnew = 0.2 * st->h;
	st->hnew = hnew;
	st->lerrold = lerr; /* log(errold), errold = max(err, 1e-4) */

	/* Events inside the step: the earliest wins; the step is redone to end on it. */
	bmc_flight_event_find(c, st, st->h, hit);
	if (hit->kind != BMC_FEV_NONE && hit->th < 1.0) {
		double he = hit->th * st->h;

		if (he < 1e-6)
			he = 1e-6;
		if (bmc_flight_dp_step(c, st, he, &err) != 0)
			return left_data(c, res, cause);
		st->h = he;
	}
	return BMC_OK;
}
