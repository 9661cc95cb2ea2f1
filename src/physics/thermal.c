/* Heat flows of the film and the gas: the thesis's Appendix B, (B1)-(B10), with the solar and IR
 * environment of PHYSICS-REFERENCE section 1.2-1.3 where the thesis names a flux without a formula. */
#include "config.h"

#include <math.h>

#include "base/cause.h"
#include "base/constants.h"
#include "base/fastmath.h"
#include "mission/mission.h"
#include "physics/gas.h"
#include "physics/thermal.h"

/* Free convection switches correlation at this Rayleigh number (Kreith; PHYSICS-REFERENCE 1.6). */
#define RA_FREE_SWITCH 1.5e8

int
bmc_thermal_film_set(struct bmc_thermal_film *f, int model, int gas, double alpha, double tau,
		     double alpha_ir, double tau_ir, double eps, double c_f, char **cause)
{
	double r = 1.0 - alpha - tau, rir = 1.0 - alpha_ir - tau_ir;
	const double slack = 1e-12;

	if (!(alpha >= 0 && alpha <= 1 && tau >= 0 && tau <= 1 && alpha_ir >= 0 && alpha_ir <= 1 &&
	      tau_ir >= 0 && tau_ir <= 1 && eps >= 0 && eps <= 1 && c_f > 0 && isfinite(c_f))) {
		bmc_cause_set(cause, "the film's optics (film.absorptivity %g, film.transmissivity %g, "
			      "film.absorptivity_ir %g, film.transmissivity_ir %g, film.emissivity %g) "
			      "must each be between 0 and 1, and film.specific_heat_jkgk (%g) positive.",
			      alpha, tau, alpha_ir, tau_ir, eps, c_f);
		return BMC_EINPUT;
	}
	if (r < -slack || r >= 1.0) {
		bmc_cause_set(cause, "film.absorptivity + film.transmissivity = %g + %g; the visible "
			      "reflectivity 1 - alpha - tau (%g) must be in [0, 1): the sum at most 1 and "
			      "more than 0.", alpha, tau, r);
		return BMC_EINPUT;
	}
	if (rir < -slack || rir >= 1.0) {
		bmc_cause_set(cause, "film.absorptivity_ir + film.transmissivity_ir = %g + %g; the IR "
			      "reflectivity 1 - alpha_IR - tau_IR (%g) must be in [0, 1): the sum at most "
			      "1 and more than 0.", alpha_ir, tau_ir, rir);
		return BMC_EINPUT;
	}
	f->model = model;
	f->gas = gas;
	f->alpha = alpha;
	f->tau = tau;
	f->alpha_ir = alpha_ir;
	f->tau_ir = tau_ir;
	f->eps = eps;
	f->c_f = c_f;
	f->r = r > 0 ? r : 0.0;
	f->r_ir = rir > 0 ? rir : 0.0;
	f->r_eff = f->r / (1.0 - f->r);
	if (model == BMC_THERMAL_THESIS) {
		/* Appendix B as printed: r_effIR = r_eff + r_eff^2 + ..., from the visible r. */
		if (f->r >= 0.5) {
			bmc_cause_set(cause, "thermal.model = thesis: the printed IR series r_eff + "
				      "r_eff^2 + ... diverges for a visible reflectivity 1 - alpha - tau "
				      "of 0.5 or more (here %g); use thermal.model = corrected.", f->r);
			return BMC_EINPUT;
		}
		f->r_eff_ir = f->r_eff / (1.0 - f->r_eff);
		if (alpha_ir * (1.0 + f->r_eff_ir) > 1.0) {
			bmc_cause_set(cause, "thermal.model = thesis: with the printed r_effIR (%g, from "
				      "the visible reflectivity %g) a film of film.absorptivity_ir %g would "
				      "absorb more of its own inner emission than it emits; use "
				      "thermal.model = corrected.", f->r_eff_ir, f->r, alpha_ir);
			return BMC_EINPUT;
		}
	} else {
		f->r_eff_ir = f->r_ir / (1.0 - f->r_ir);
	}
	f->fac_vis = 1.0 + f->tau * (1.0 + f->r_eff);
	f->fac_ir = 1.0 + f->tau_ir * (1.0 + f->r_eff_ir);
	return BMC_OK;
}

int
bmc_thermal_film_init(const struct bmc_mission *m, struct bmc_thermal_film *f, char **cause)
{
	return bmc_thermal_film_set(f, m->thermal.model, m->balloon.gas, m->film.absorptivity,
				    m->film.transmissivity, m->film.absorptivity_ir,
				    m->film.transmissivity_ir, m->film.emissivity,
				    m->film.specific_heat_jkgk, cause);
}

void
bmc_thermal_film_limits(const struct bmc_thermal_film *b, double *alpha_max, double *eps_max)
{
	double air_max = 1.0 - b->r_ir;

	*alpha_max = 1.0 - b->r;
	if (b->model == BMC_THERMAL_THESIS && 1.0 / (1.0 + b->r_eff_ir) < air_max)
		air_max = 1.0 / (1.0 + b->r_eff_ir);
	if (b->eps > 0 && b->alpha_ir > 0)
		*eps_max = fmin(1.0, b->eps * air_max / b->alpha_ir);
	else
		*eps_max = fmin(1.0, b->eps + air_max - b->alpha_ir);
}

void
bmc_thermal_film_vary(const struct bmc_thermal_film *b, double alpha, double eps,
		      struct bmc_thermal_film *f)
{
	double amax, emax, air;

	if (alpha == b->alpha && eps == b->eps) {
		*f = *b;
		return;
	}
	bmc_thermal_film_limits(b, &amax, &emax);
	alpha = fmin(fmax(alpha, 0.0), amax);
	eps = fmin(fmax(eps, 0.0), emax);
	air = b->eps > 0 && b->alpha_ir > 0 ? b->alpha_ir * eps / b->eps
					   : b->alpha_ir + (eps - b->eps);
	air = fmin(fmax(air, 0.0), 1.0 - b->r_ir);
	*f = *b;
	f->alpha = alpha;
	f->tau = fmax(0.0, 1.0 - b->r - alpha);
	f->alpha_ir = air;
	f->tau_ir = fmax(0.0, 1.0 - b->r_ir - air);
	f->eps = eps;
	f->fac_vis = 1.0 + f->tau * (1.0 + f->r_eff);
	f->fac_ir = 1.0 + f->tau_ir * (1.0 + f->r_eff_ir);
}

double
bmc_thermal_heat_capacity(const struct bmc_thermal_film *f, double m_envelope_kg, double a_surf_m2,
			  double s_full_m2)
{
	if (f->model == BMC_THERMAL_THESIS || !(s_full_m2 > 0))
		return f->c_f * m_envelope_kg;
	return f->c_f * m_envelope_kg * fmin(1.0, a_surf_m2 / s_full_m2);
}

double
bmc_thermal_transmittance(double am)
{
	return 0.5 * (exp(-0.65 * am) + exp(-0.095 * am));
}

void
bmc_thermal_radiation(double sin_elv, double i0, double p_pa, double z_m, double albedo,
		      double eps_ground, double t_ground_k, struct bmc_thermal_rad *r)
{
	double pr = p_pa / BMC_P0, am, ratio, dip_sin, tg2, tr;

	r->sin_elv = sin_elv;
	r->q_diffuse = 0.0;
	/* The Sun is up while it is above the dipped horizon: elevation > -acos(R/(R+z)). */
	ratio = BMC_R_EARTH_VIEW / (BMC_R_EARTH_VIEW + (z_m > 0 ? z_m : 0));
	dip_sin = sqrt(1.0 - ratio * ratio);
	if (sin_elv > -dip_sin) {
		am = BMC_THERMAL_SOLAR_HAZE * pr *
		     (sqrt(BMC_THERMAL_AM_A + (BMC_THERMAL_AM_B * sin_elv) * (BMC_THERMAL_AM_B * sin_elv)) -
		      BMC_THERMAL_AM_B * sin_elv);
		tr = bmc_thermal_transmittance(am);
		r->q_sun = i0 * tr;
		/* Diffuse sky light, 0.5 I0 sin(ELV) (1 - tau)/(1 - 1.4 ln tau) (Dai et al. 2012
		 * eq. 6, as in tkschuler/EarthSHAB radiation.py; PHYSICS-REFERENCE 1.2 [V]). */
		if (sin_elv > 0 && tr > 0 && tr < 1)
			r->q_diffuse = 0.5 * i0 * sin_elv * (1.0 - tr) / (1.0 - 1.4 * log(tr));
	} else {
		r->q_sun = 0.0;
	}
	/* (B10): albedo = Albedo I_sun sin(ELV); planetary IR = eps_g sigma T_g^4 tau_atmIR (Farley 24). */
	r->q_albedo = sin_elv > 0 ? albedo * r->q_sun * sin_elv : 0.0;
	tg2 = t_ground_k * t_ground_k;
	r->q_ir_planet = eps_ground * BMC_SIGMA * tg2 * tg2 *
			 (1.716 - 0.5 * (exp(-0.65 * pr) + exp(-0.095 * pr)));
	r->q_ir_sky = fmax(BMC_THERMAL_SKY_IR_0 - BMC_THERMAL_SKY_IR_SLOPE * (z_m > 0 ? z_m : 0),
			   BMC_THERMAL_SKY_IR_MIN);
	/* (B8): 0.5 (1 - cos(asin(R/(R+z)))) = 0.5 (1 - sqrt(1 - (R/(R+z))^2)). */
	r->view_factor = 0.5 * (1.0 - dip_sin);
}

void
bmc_thermal_gas_props(int gas, double t_k, double *k, double *pr)
{
	const struct bmc_gas_props *g = bmc_gas_props(gas);

	*k = g->k_273 * exp(g->k_exponent * log(t_k / 273.15));
	*pr = g->prandtl;
}

double
bmc_thermal_gas_viscosity(int gas, double t_k)
{
	const struct bmc_gas_props *g = bmc_gas_props(gas);
	double x = t_k / 273.15;

	return g->mu0 * x * sqrt(x) * (273.15 + g->sutherland_k) / (t_k + g->sutherland_k);
}

/* What the heat flows of one place and gas temperature hold fixed while the film's temperature
 * varies: the absorbed fluxes, the forced convection and the internal group's factors. */
struct film_fixed {
	const struct bmc_thermal_film *f;
	const struct bmc_thermal_air *a;
	const struct bmc_thermal_geom *g;
	double t_gas, d, absorbed, hc_forced, pr_air, mu_in;
	struct bmc_thermal_q q;  /* the fixed flows filled in */
};

static void
film_fixed_init(const struct bmc_thermal_film *f, const struct bmc_thermal_rad *r,
		const struct bmc_thermal_air *a, const struct bmc_thermal_geom *g, double t_gas,
		struct film_fixed *x)
{
	double a_proj, re;
	int thesis = f->model == BMC_THERMAL_THESIS;
	struct bmc_thermal_q *q = &x->q;

	x->f = f;
	x->a = a;
	x->g = g;
	x->t_gas = t_gas;
	x->d = 2.0 * g->r_max;
	/* Projected area against the Sun, Farley's natural shape: A_top (0.9125 + 0.0875 cos(pi - 2 ELV))
	 * = A_top (0.825 + 0.175 sin^2 ELV) (PHYSICS-REFERENCE 1.8 [R]). */
	a_proj = g->a_top * (0.825 + 0.175 * r->sin_elv * r->sin_elv);
	q->sun = f->alpha * a_proj * r->q_sun * f->fac_vis;                            /* (B1) */
	/* (B2); the corrected model lets only the part that sees the ground take the albedo, as
	 * (B3) does for the ground's IR. */
	q->albedo = f->alpha * g->a_surf * r->q_albedo * f->fac_vis * (thesis ? 1.0 : r->view_factor);
	q->ir_planet = f->alpha_ir * g->a_surf * r->q_ir_planet * f->fac_ir * r->view_factor; /* (B3) */
	if (thesis) {
		q->ir_sky = q->diffuse = 0.0;
	} else {
		/* the sky's share of the surface, 1 - ViewFactor, takes sky IR and diffuse light */
		q->ir_sky = f->alpha_ir * g->a_surf * r->q_ir_sky * f->fac_ir * (1.0 - r->view_factor);
		q->diffuse = f->alpha * g->a_surf * r->q_diffuse * f->fac_vis * (1.0 - r->view_factor);
	}
	x->absorbed = q->sun + q->albedo + q->ir_planet + q->ir_sky + q->diffuse;
	x->pr_air = a->mu_air * BMC_CP_AIR / a->k_air;
	re = a->rho_air * a->speed_ms * x->d / a->mu_air;
	x->hc_forced = a->k_air / x->d * (2.0 + (re > 0 ? 0.41 * exp(0.55 * log(re)) : 0.0));
	/* (B9) internal: with mu_air as printed, or the lifting gas's own viscosity (the group is the
	 * gas's Grashof number) */
	x->mu_in = thesis ? a->mu_air : bmc_thermal_gas_viscosity(f->gas, t_gas);
}

/* The flows that depend on the film temperature t_film, the net, and the net's slope in t_film;
 * returns a bound on the net's curvature |d2 net / dT_film2| (W/K^2) there. */
static double
film_fixed_eval(const struct film_fixed *x, double t_film, struct bmc_thermal_q *q)
{
	const struct bmc_thermal_film *f = x->f;
	const struct bmc_thermal_air *a = x->a;
	const struct bmc_thermal_geom *g = x->g;
	double d = x->d, tf2 = t_film * t_film, tf4 = tf2 * tf2, t_gas = x->t_gas;
	double t_avg, rho_avg, nu, ra, nu_free, dnu_free, hc_free, dt, xg, dext, din, dhc, dti, curv;

	*q = x->q;
	q->ir_film = BMC_SIGMA * f->eps * f->alpha_ir * g->a_surf * tf4 * (1.0 + f->r_eff_ir); /* (B4) */
	q->ir_out = BMC_SIGMA * f->eps * g->a_surf * 2.0 * tf4;                         /* (B7) */

	/* (B9) external: max of free (Kreith's sphere correlation, PHYSICS-REFERENCE 1.6) and forced. */
	t_avg = 0.5 * (t_film + a->t_air_k);
	rho_avg = a->p_pa / (BMC_R_AIR * t_avg);
	nu = a->mu_air / rho_avg;
	dt = fabs(t_film - a->t_air_k);
	ra = x->pr_air * a->g * dt * d * d * d / (t_avg * nu * nu);
	if (ra < RA_FREE_SWITCH) {
		double r4 = sqrt(sqrt(ra));

		nu_free = 2.0 + 0.6 * r4;
		dnu_free = 0.15 * r4;            /* d nu_free / d ln Ra */
	} else {
		nu_free = 0.1 * exp(0.34 * log(ra));
		dnu_free = 0.34 * nu_free;
	}
	hc_free = nu_free * a->k_air / d;
	if (hc_free > x->hc_forced) {
		/* Ra ~ |T_film - T_air| / t_avg^3 (nu ~ t_avg at the film's pressure), so
		 * (T_air - T_film) d hc / dT_film = k/d dnu/dlnRa (-1 + 1.5 (T_film - T_air) / t_avg) */
		q->hc_ext = hc_free;
		dhc = dnu_free * a->k_air / d * (1.0 - 1.5 * (t_film - a->t_air_k) / t_avg);
		dext = -g->a_eff * (hc_free + dhc);
		/* the free flow goes as |dT|^(1 + p), p <= 0.34 */
		curv = dt > 0 ? 1.34 * g->a_eff * dnu_free * a->k_air / d / dt : HUGE_VAL;
	} else {
		q->hc_ext = x->hc_forced;
		dext = -g->a_eff * x->hc_forced;
		curv = 0.0;
	}
	/* (B9) internal: 0.13 k_gas (rho_gas^2 g |dT| Pr_gas / (T_gas mu^2))^(1/3) */
	xg = a->rho_gas * a->rho_gas * a->g * fabs(t_film - t_gas) * a->pr_gas /
	     (t_gas * x->mu_in * x->mu_in);
	q->hc_int = 0.13 * a->k_gas * bmc_cbrt(xg);
	din = 4.0 / 3.0 * g->a_eff * q->hc_int;
	q->ext = (a->t_air_k - t_film) * g->a_eff * q->hc_ext; /* (B5) */
	q->in = (t_film - t_gas) * g->a_eff * q->hc_int;       /* (B6) */
	q->film_net = x->absorbed + q->ir_film + q->ext - q->in - q->ir_out;
	q->dnet_dtf = 4.0 * (q->ir_film - q->ir_out) / t_film + dext - din;
	/* the internal flow goes as |T_film - T_gas|^(4/3), the radiation as T_film^4 */
	dti = fabs(t_film - t_gas);
	curv += dti > 0 ? 1.0 / 3.0 * din / dti : HUGE_VAL;
	return curv + 12.0 * fabs(q->ir_film - q->ir_out) / tf2;
}

void
bmc_thermal_fluxes(const struct bmc_thermal_film *f, const struct bmc_thermal_rad *r,
		   const struct bmc_thermal_air *a, const struct bmc_thermal_geom *g, double t_film,
		   double t_gas, struct bmc_thermal_q *q)
{
	struct film_fixed x;

	film_fixed_init(f, r, a, g, t_gas, &x);
	film_fixed_eval(&x, t_film, q);
}

double
bmc_thermal_film_quasi_steady(const struct bmc_thermal_film *f, const struct bmc_thermal_rad *r,
			      const struct bmc_thermal_air *a, const struct bmc_thermal_geom *g,
			      double t_gas, double guess, double c_film, double rate,
			      struct bmc_thermal_q *q, struct bmc_thermal_qs *qs)
{
	struct film_fixed x;
	double t = guess, step = 0.0, slope = -1.0, curv;
	int i;

	film_fixed_init(f, r, a, g, t_gas, &x);
	for (i = 0; i < BMC_THERMAL_BALANCE_ITER; i++) {
		curv = film_fixed_eval(&x, t, q);
		slope = q->dnet_dtf;
		if (!(slope < 0)) /* the balance is stable; a flat slope only where nothing is exchanged */
			slope = -1e-9 - fabs(q->film_net);
		step = -q->film_net / slope;
		if (step > BMC_THERMAL_BALANCE_MAX_STEP_K)
			step = BMC_THERMAL_BALANCE_MAX_STEP_K;
		else if (step < -BMC_THERMAL_BALANCE_MAX_STEP_K)
			step = -BMC_THERMAL_BALANCE_MAX_STEP_K;
		t += step;
		/* Newton's error after the step: about curv / (2 |slope|) step^2 */
		if (fabs(step) < 1.0 &&
		    0.5 * curv / -slope * step * step < BMC_THERMAL_BALANCE_TOL_K)
			break;
	}
	qs->t_balance = t;
	qs->tau = c_film / -slope;
	qs->dtb_dtgas = 4.0 / 3.0 * g->a_eff * q->hc_int / -slope;
	qs->dtb_dtair = g->a_eff * q->hc_ext / -slope;
	t -= qs->tau * rate;
	qs->in = bmc_thermal_gas_intake(f, a, g, t_gas, t, x.mu_in);
	return t;
}

void
bmc_thermal_intake_model_init(const struct bmc_thermal_film *f, double r_gas, double t_s,
			      double pr_gas, struct bmc_thermal_intake_model *m)
{
	const struct bmc_gas_props *g = bmc_gas_props(f->gas);
	double mu = bmc_thermal_gas_viscosity(f->gas, t_s), a = t_s / (t_s + g->sutherland_k);
	/* mu / mu_s = (1 + u)^1.5 / (1 + a u) = 1 + b1 u + b2 u^2 + ... */
	double b1 = 1.5 - a, b2 = 0.375 - 1.5 * a + a * a;
	/* ln of (1 + u)^-3 (mu / mu_s)^-2 = -(3 + 2 b1) u + (1.5 - 2 b2 + b1^2) u^2 + ... */
	double l1 = -(3.0 + 2.0 * b1), l2 = 1.5 - 2.0 * b2 + b1 * b1;

	m->t_s = t_s;
	m->inv_t_s = 1.0 / t_s;
	m->c0 = 1.0 / (r_gas * r_gas * t_s * t_s * t_s * mu * mu);
	m->c1 = l1;
	m->c2 = l2 + 0.5 * l1 * l1;
	m->pr = pr_gas;
}

double
bmc_thermal_intake_model_eval(const struct bmc_thermal_intake_model *m, double k_gas, double a_eff,
			      double p_pa, double g, double t_gas, double t_film)
{
	double u = (t_gas - m->t_s) * m->inv_t_s, d = t_film - t_gas;

	return d * a_eff * 0.13 * k_gas *
	       bmc_cbrt(m->c0 * (1.0 + u * (m->c1 + m->c2 * u)) * p_pa * p_pa * g * fabs(d) * m->pr);
}

double
bmc_thermal_gas_intake(const struct bmc_thermal_film *f, const struct bmc_thermal_air *a,
		       const struct bmc_thermal_geom *g, double t_gas, double t_film, double mu_in)
{
	if (!(mu_in > 0))
		mu_in = f->model == BMC_THERMAL_THESIS ? a->mu_air : bmc_thermal_gas_viscosity(f->gas, t_gas);
	/* (B6) at T_film: what the gas takes */
	return (t_film - t_gas) * g->a_eff * 0.13 * a->k_gas *
	       bmc_cbrt(a->rho_gas * a->rho_gas * a->g * fabs(t_film - t_gas) * a->pr_gas /
			(t_gas * mu_in * mu_in));
}
