/* The natural-shape (Yajima Sigma-shape) envelope of eqs. (1)-(2) and Appendix A. */
#include "config.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include "weather/atmosphere.h"
#include "base/cause.h"
#include "base/constants.h"
#include "base/fastmath.h"
#include "physics/envelope.h"
#include "physics/gas.h"
#include "mission/mission.h"

/* State along the gore, all scaled by lambda: r, z, theta, tau = r T_theta / (b lambda^3), S, V. */
enum { Y_R, Y_Z, Y_TH, Y_TAU, Y_S, Y_V, NY };

/* The scaled gore grows about like 5 Sigma for heavy films: the longest gore tried and the scan
 * step for the apex crossing grow with k Sigma. */
#define S_MAX(ks) (40.0 + 40.0 * (ks))
#define S_CHUNK(ks) (0.02 * fmax(1.0, (ks)))
#define ODE_EPS 1e-11

struct shape {
	double ks;            /* k Sigma = w / (b lambda) */
	gsl_odeiv2_driver *drv;
};

/* d/ds of the state: eqs. (1) with T_phi = 0 and the zero-pressure level at the base. */
static int
shape_rhs(double s, const double y[], double dyds[], void *params)
{
	const struct shape *sh = params;
	double st = sin(y[Y_TH]), ct = cos(y[Y_TH]);

	(void)s;
	dyds[Y_R] = st;
	dyds[Y_Z] = ct;
	dyds[Y_TH] = -y[Y_R] * (sh->ks * st + y[Y_Z]) / y[Y_TAU];
	dyds[Y_TAU] = sh->ks * y[Y_R] * ct;
	dyds[Y_S] = 2.0 * BMC_PI * y[Y_R];
	dyds[Y_V] = BMC_PI * y[Y_R] * y[Y_R] * ct;
	return GSL_SUCCESS;
}

/* The initial state of eq. (2): r = z = S = V = 0, r T = 1 / (2 pi cos theta0). */
static void
shape_start(double theta0, double y[NY])
{
	memset(y, 0, NY * sizeof y[0]);
	y[Y_TH] = theta0;
	y[Y_TAU] = 1.0 / (2.0 * BMC_PI * cos(theta0));
}

/* Integrates the state y from s0 to s1 (s1 > s0). */
static int
shape_advance(struct shape *sh, double s0, double s1, double y[NY])
{
	double s = s0;
	int rc;

	if (s1 <= s0)
		return GSL_SUCCESS;
	gsl_odeiv2_driver_reset(sh->drv);
	gsl_odeiv2_driver_reset_hstart(sh->drv, fmin(1e-3, s1 - s0));
	rc = gsl_odeiv2_driver_apply(sh->drv, &s, s1, y);
	return rc;
}

/* Which component of the state (Y_R or Y_TH) and the level it crosses, for the event search. */
struct crossing {
	int comp;
	double level;
};

/* Finds s in (sa, sb) where y[comp] crosses the level, given the state ya at sa (on one side) and
 * the value at sb (on the other); leaves the state there in y. Illinois false position. */
static int
shape_locate(struct shape *sh, double sa, const double ya[NY], double sb, double fb,
	     struct crossing c, double *s_out, double y[NY])
{
	double a = 0.0, b = sb - sa, fa = ya[c.comp] - c.level, h, fh;
	int side = 0, it, rc;

	for (it = 0; it < 100; it++) {
		h = (a * fb - b * fa) / (fb - fa);
		if (!(h > a && h < b))
			h = 0.5 * (a + b);
		memcpy(y, ya, NY * sizeof y[0]);
		if ((rc = shape_advance(sh, sa, sa + h, y)) != GSL_SUCCESS)
			return rc;
		fh = y[c.comp] - c.level;
		if (fabs(fh) < 1e-13 || b - a < 1e-13)
			break;
		if ((fh > 0) == (fa > 0)) {
			a = h;
			fa = fh;
			if (side == -1)
				fb *= 0.5;
			side = -1;
		} else {
			b = h;
			fb = fh;
			if (side == 1)
				fa *= 0.5;
			side = 1;
		}
	}
	*s_out = sa + h;
	return GSL_SUCCESS;
}

/* Integrates from the base until r returns to 0 (the apex); the gore length and the state there. */
static int
shape_shoot(struct shape *sh, double theta0, double *ls, double y[NY])
{
	double ya[NY], s = 0.0, sa, smax = S_MAX(sh->ks), ds = S_CHUNK(sh->ks);
	struct crossing c = { Y_R, 0.0 };
	int rc;

	shape_start(theta0, y);
	while (s < smax) {
		memcpy(ya, y, sizeof ya);
		sa = s;
		if ((rc = shape_advance(sh, s, s + ds, y)) != GSL_SUCCESS)
			return rc;
		s += ds;
		if (y[Y_R] <= 0.0)
			return shape_locate(sh, sa, ya, s, y[Y_R], c, ls, y);
		/* a curve that turns down past the horizontal without closing never will */
		if (y[Y_TH] < -BMC_PI)
			return GSL_EFAILED;
	}
	return GSL_EMAXITER;
}

struct shoot_params {
	struct shape *sh;
	int failed;
};

/* theta(apex) + pi/2 as a function of theta0: zero for the natural shape. */
static double
apex_residual(double theta0, void *params)
{
	struct shoot_params *p = params;
	double y[NY], ls;

	if (shape_shoot(p->sh, theta0, &ls, y) != GSL_SUCCESS) {
		p->failed = 1;
		return GSL_NAN;
	}
	return y[Y_TH] + BMC_PI / 2.0;
}

/* Solves the scaled shape for k Sigma: theta0 and the scaled gore length. */
static int
shape_solve(struct shape *sh, double *theta0, char **cause)
{
	struct shoot_params p = { sh, 0 };
	gsl_function fn = { apex_residual, &p };
	gsl_root_fsolver *rs;
	double lo = 0, hi = 0, f, t, prev_t = 0, prev_f = GSL_NAN;
	int i, found = 0, it, rc = GSL_CONTINUE;

	/* bracket: scan theta0 over (0, 88 deg] in 2 deg steps, then towards 90 deg geometrically in
	 * cos theta0 (heavy films, Sigma above about 1, close the envelope only very near 90 deg) */
	for (i = 1; i <= 44 + 36 && !found; i++) {
		t = i <= 44 ? i * (BMC_PI / 90.0) : acos(cos(88.0 * BMC_PI / 180.0) * pow(0.6, i - 44));
		p.failed = 0;
		f = apex_residual(t, &p);
		if (!isnan(f) && !isnan(prev_f) && (f > 0) != (prev_f > 0)) {
			lo = prev_t;
			hi = t;
			found = 1;
		}
		prev_t = t;
		prev_f = f;
	}
	if (!found) {
		bmc_cause_set(cause, "the natural-shape design found no film angle at the base that "
				     "closes the envelope at the apex (Sigma = %.4g): the film is too heavy "
				     "for the payload; use a thinner film or a heavier payload.",
			      sh->ks * cbrt(2.0 * BMC_PI));
		return BMC_EFAIL;
	}
	if ((rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent)) == NULL)
		return BMC_ENOMEM;
	gsl_root_fsolver_set(rs, &fn, lo, hi);
	for (it = 0; it < 100 && rc == GSL_CONTINUE; it++) {
		p.failed = 0;
		if (gsl_root_fsolver_iterate(rs) != GSL_SUCCESS || p.failed)
			break;
		rc = gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs),
					    1e-13, 0.0);
	}
	*theta0 = gsl_root_fsolver_root(rs);
	gsl_root_fsolver_free(rs);
	if (rc != GSL_SUCCESS) {
		bmc_cause_set(cause, "the natural-shape shooting on the initial film angle did not "
				     "converge (Sigma = %.4g).", sh->ks * cbrt(2.0 * BMC_PI));
		return BMC_EFAIL;
	}
	return BMC_OK;
}

double
bmc_envelope_gas_mass(double gross_mass_kg, double free_lift, double gas_constant)
{
	/* net lift of a gas mass M at air temperature and pressure: M (R_gas / R_air - 1) */
	return (1.0 + free_lift) * gross_mass_kg / (gas_constant / BMC_R_AIR - 1.0);
}

static int
check_spec(const struct bmc_envelope_spec *sp, char **cause)
{
	if (!(sp->payload_mass_kg > 0.0) || !isfinite(sp->payload_mass_kg)) {
		bmc_cause_set(cause, "the payload mass %g kg is not allowed: it must be a positive number.",
			      sp->payload_mass_kg);
		return BMC_EINPUT;
	}
	if (!(sp->film_thickness_m >= 0.0) || !isfinite(sp->film_thickness_m)) {
		bmc_cause_set(cause, "the film thickness %g m is not allowed: it must be zero or positive.",
			      sp->film_thickness_m);
		return BMC_EINPUT;
	}
	if (!(sp->film_density_kgm3 >= 0.0) || !isfinite(sp->film_density_kgm3)) {
		bmc_cause_set(cause, "the film density %g kg/m3 is not allowed: it must be zero or "
				     "positive.", sp->film_density_kgm3);
		return BMC_EINPUT;
	}
	if (!(sp->target_altitude_m >= 0.0 && sp->target_altitude_m <= 86000.0)) {
		bmc_cause_set(cause, "the target altitude %g m is not allowed: the design uses the "
				     "standard atmosphere from 0 to 86000 m.", sp->target_altitude_m);
		return BMC_EINPUT;
	}
	if (!(sp->free_lift > -1.0) || !isfinite(sp->free_lift)) {
		bmc_cause_set(cause, "the free lift %g is not allowed: it must be greater than -1.",
			      sp->free_lift);
		return BMC_EINPUT;
	}
	if (!(sp->gas_constant > BMC_R_AIR) || !isfinite(sp->gas_constant)) {
		bmc_cause_set(cause, "the gas constant %g J/(kg K) is not allowed: a lifting gas is "
				     "lighter than air (R above %.3f).", sp->gas_constant, BMC_R_AIR);
		return BMC_EINPUT;
	}
	return BMC_OK;
}

/* Fills env from the solved scaled shape: the profile along the gore, max radius, sizes. */
static int
shape_output(struct shape *sh, double theta0, double lambda, struct bmc_envelope *env)
{
	double y[NY], ya[NY], ls, s, s1, srm = 0, yr[NY];
	struct crossing c = { Y_TH, 0.0 };
	int i, rc, n = BMC_ENVELOPE_PROFILE_N;

	if ((rc = shape_shoot(sh, theta0, &ls, y)) != GSL_SUCCESS)
		return rc;
	env->gore_length_m = ls * lambda;
	env->height_m = y[Y_Z] * lambda;
	env->surface_area_m2 = y[Y_S] * lambda * lambda;
	env->volume_m3 = y[Y_V] * lambda * lambda * lambda;
	env->theta0_deg = theta0 * 180.0 / BMC_PI;

	/* the profile, equally spaced along the gore; the maximum radius where theta = 0 */
	env->profile_n = n;
	shape_start(theta0, y);
	env->profile_r_m[0] = 0.0;
	env->profile_z_m[0] = 0.0;
	env->max_radius_m = 0.0;
	for (i = 1, s = 0.0; i < n; i++) {
		s1 = ls * i / (n - 1);
		memcpy(ya, y, sizeof ya);
		if ((rc = shape_advance(sh, s, s1, y)) != GSL_SUCCESS)
			return rc;
		if (ya[Y_TH] > 0.0 && y[Y_TH] <= 0.0) {
			if ((rc = shape_locate(sh, s, ya, s1, y[Y_TH], c, &srm, yr)) != GSL_SUCCESS)
				return rc;
			env->max_radius_m = yr[Y_R] * lambda;
		}
		s = s1;
		env->profile_r_m[i] = fmax(y[Y_R], 0.0) * lambda;
		env->profile_z_m[i] = y[Y_Z] * lambda;
	}
	env->profile_r_m[n - 1] = 0.0;
	(void)srm;
	return GSL_SUCCESS;
}

int
bmc_envelope_design(const struct bmc_envelope_spec *spec, struct bmc_envelope *env, char **cause)
{
	struct bmc_atm atm;
	struct shape sh;
	gsl_odeiv2_system sys = { shape_rhs, NULL, NY, &sh };
	double drho, w, lambda, theta0;
	const double k = 1.0 / cbrt(2.0 * BMC_PI);
	int rc;

	memset(env, 0, sizeof *env);
	if ((rc = check_spec(spec, cause)) != BMC_OK)
		return rc;
	if (bmc_atm_standard(spec->target_altitude_m, &atm) != BMC_OK) {
		bmc_cause_set(cause, "the standard atmosphere is not defined at %g m.",
			      spec->target_altitude_m);
		return BMC_EINPUT;
	}
	/* b = g (rho_air - rho_gas), the gas at air temperature and pressure; g cancels in lambda
	 * and Sigma, so masses per volume and per area are used throughout */
	drho = atm.density_kgm3 * (1.0 - BMC_R_AIR / spec->gas_constant);
	w = spec->film_thickness_m * spec->film_density_kgm3; /* kg/m^2 */
	lambda = cbrt(spec->payload_mass_kg / drho);          /* (F2 / b)^(1/3), eq. (A7) */
	sh.ks = w / (drho * lambda);                          /* k Sigma_e = w_e g / (b lambda) */
	sh.drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, ODE_EPS,
						ODE_EPS);
	if (sh.drv == NULL)
		return BMC_ENOMEM;
	rc = shape_solve(&sh, &theta0, cause);
	if (rc == BMC_OK && shape_output(&sh, theta0, lambda, env) != GSL_SUCCESS) {
		bmc_cause_set(cause, "the natural-shape profile could not be integrated.");
		rc = BMC_EFAIL;
	}
	gsl_odeiv2_driver_free(sh.drv);
	if (rc != BMC_OK)
		return rc;
	env->sigma = sh.ks / k;
	env->lambda_m = lambda;
	env->envelope_mass_kg = w * env->surface_area_m2;
	env->gross_mass_kg = spec->payload_mass_kg + env->envelope_mass_kg;
	env->gas_mass_kg =
		bmc_envelope_gas_mass(env->gross_mass_kg, spec->free_lift, spec->gas_constant);
	env->total_mass_kg = env->gross_mass_kg + env->gas_mass_kg;
	/* the ascent shapes; without them (shapes_n = 0) a flight asking for them says so */
	bmc_envelope_shapes_build(env, NULL);
	return BMC_OK;
}

/* Natural-shape bubble relations (PHYSICS-REFERENCE 1.8, Farley): D = 1.383 v^(1/3),
 * A_s = 2.582 D^2 = 4.94 v^(2/3), bubble gore length L_b = 1.37 D. */
#define BUBBLE_D 1.383
#define BUBBLE_S 4.94
#define BUBBLE_L (1.37 * 1.383)

void
bmc_envelope_bubble_init(const struct bmc_envelope *env, double volume_factor,
			 struct bmc_envelope_bubble *b)
{
	double c1 = cbrt(volume_factor), cd = cbrt(env->volume_m3);

	b->vmax_m3 = env->volume_m3 * volume_factor;
	b->r_full_m = env->max_radius_m * c1;
	b->s_full_m2 = env->surface_area_m2 * c1 * c1;
	/* the design over the bubble relation at full inflation: the same for any volume factor */
	b->r_ratio = fmin(env->max_radius_m / (0.5 * BUBBLE_D * cd), 1.0);
	b->s_ratio = fmin(env->surface_area_m2 / (BUBBLE_S * cd * cd), 1.0);
	b->l_ratio = fmin(env->gore_length_m / (BUBBLE_L * cd), 1.0);
	b->inv_vmax = 1.0 / b->vmax_m3;
	b->inv_r_ratio = 1.0 / b->r_ratio;
	b->inv_s_ratio = 1.0 / b->s_ratio;
	b->inv_l_ratio = 1.0 / b->l_ratio;
	b->shapes = NULL;
}

/* Each quantity is full value * min(1, x^p / ratio) with x = (v / V_max)^(1/3): the bubble
 * relation, scaled up (ratio = 1) when it falls short of the design at full inflation, capped
 * by the design otherwise (ratio < 1). */
void
bmc_envelope_bubble_geometry(const struct bmc_envelope_bubble *b, double v_m3,
			     struct bmc_envelope_geometry *g)
{
	double x, r, as, frac;

	if (!(v_m3 > 0.0) || !(b->vmax_m3 > 0.0)) {
		memset(g, 0, sizeof *g);
		return;
	}
	if (v_m3 >= b->vmax_m3) {
		g->volume_m3 = b->vmax_m3;
		g->max_radius_m = b->r_full_m;
		g->top_area_m2 = BMC_PI * b->r_full_m * b->r_full_m;
		g->surface_area_m2 = b->s_full_m2;
		g->effective_area_m2 = b->s_full_m2;
		g->top_area_dlnv = 0.0;
		return;
	}
	x = bmc_cbrt(v_m3 * b->inv_vmax);
	r = x * b->inv_r_ratio;
	r = b->r_full_m * (r < 1.0 ? r : 1.0);
	as = x * x * b->inv_s_ratio;
	as = b->s_full_m2 * (as < 1.0 ? as : 1.0);
	/* fraction of the film deployed: (1 - cos(pi L_b / L_gore)) / 2, 1 at full inflation */
	frac = x * b->inv_l_ratio;
	frac = frac < 1.0 ? 0.5 * (1.0 - bmc_cospi01(frac)) : 1.0;
	g->volume_m3 = v_m3;
	g->max_radius_m = r;
	g->top_area_m2 = BMC_PI * r * r;
	g->surface_area_m2 = as;
	g->effective_area_m2 = 0.65 * as + 0.35 * b->s_full_m2 * frac;
	g->top_area_dlnv = r < b->r_full_m ? 2.0 / 3.0 : 0.0;
}

void
bmc_envelope_geometry(const struct bmc_envelope *env, double volume_factor, double v_m3,
		      struct bmc_envelope_geometry *g)
{
	struct bmc_envelope_bubble b;

	bmc_envelope_bubble_init(env, volume_factor, &b);
	bmc_envelope_bubble_geometry(&b, v_m3, g);
}

void
bmc_envelope_spec_from_mission(const struct bmc_mission *m, struct bmc_envelope_spec *spec)
{
	memset(spec, 0, sizeof *spec);
	spec->payload_mass_kg = m->balloon.payload_mass_kg;
	spec->film_thickness_m = m->balloon.film_thickness_m;
	spec->film_density_kgm3 = m->balloon.film_density_kgm3;
	spec->target_altitude_m = m->balloon.target_altitude_m;
	spec->free_lift = m->balloon.free_lift;
	spec->gas_constant = bmc_gas_props(m->balloon.gas)->r;
}
