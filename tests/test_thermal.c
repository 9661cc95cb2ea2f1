/* Appendix B's heat flows against hand computation from the printed formulas, and the limits. */
#include "config.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/cause.h"
#include "base/constants.h"
#include "mission/mission.h"
#include "physics/gas.h"
#include "physics/thermal.h"
#include "testlib.h"

static struct bmc_mission mis;

static void
film_props(double a, double t, double air, double tir, double e)
{
	bmc_mission_defaults(&mis);
	mis.film.absorptivity = a;
	mis.film.transmissivity = t;
	mis.film.absorptivity_ir = air;
	mis.film.transmissivity_ir = tir;
	mis.film.emissivity = e;
	mis.film.specific_heat_jkgk = 2092.0;
}

START_TEST(test_film_series)
{
	struct bmc_thermal_film f;
	char *cause = NULL;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	mis.thermal.model = BMC_THERMAL_THESIS;
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_OK);
	/* r = 0.07: r_eff = 0.07/0.93; as printed r_effIR = r_eff/(1 - r_eff) = 0.07/0.86. */
	ck_assert_double_eq_tol(f.r_eff, 0.07 / 0.93, 1e-12);
	ck_assert_double_eq_tol(f.r_eff_ir, 0.07 / 0.86, 1e-12);
	ck_assert_double_eq_tol(f.fac_vis, 1.0 + 0.88 * (1.0 + 0.07 / 0.93), 1e-12);
	ck_assert_double_eq_tol(f.fac_ir, 1.0 + 0.78 * (1.0 + 0.07 / 0.86), 1e-12);
	/* Corrected: r_effIR from r_IR = 1 - 0.15 - 0.78 = 0.07 (here equal to r). */
	film_props(0.05, 0.88, 0.15, 0.70, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_OK);
	ck_assert_double_eq_tol(f.r_eff_ir, 0.15 / 0.85, 1e-12);
	ck_assert_double_eq_tol(f.fac_ir, 1.0 + 0.70 / 0.85, 1e-12);
	/* A reflective film, where the printed series diverges (review: 727 K, NaN): finite here,
	 * refused by the thesis model. */
	film_props(0.05, 0.46, 0.15, 0.78, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_OK);
	ck_assert_double_eq_tol(f.r_eff_ir, 0.07 / 0.93, 1e-12);
	mis.thermal.model = BMC_THERMAL_THESIS;
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_EINPUT);
	ck_assert_ptr_nonnull(strstr(cause, "thermal.model = corrected"));
	bmc_cause_free(&cause);
	film_props(0.05, 0.40, 0.15, 0.78, 0.15); /* r = 0.55: the series diverges */
	mis.thermal.model = BMC_THERMAL_THESIS;
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_EINPUT);
	bmc_cause_free(&cause);
	/* Reflectivity 1: nothing absorbed or passed. */
	film_props(0.0, 0.0, 0.15, 0.78, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_EINPUT);
	ck_assert_ptr_nonnull(strstr(cause, "film.absorptivity + film.transmissivity"));
	bmc_cause_free(&cause);
	film_props(0.05, 0.88, 0.0, 0.0, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_EINPUT);
	ck_assert_ptr_nonnull(strstr(cause, "film.absorptivity_ir"));
	bmc_cause_free(&cause);
	/* The error path: more than all the light. */
	film_props(0.3, 0.8, 0.15, 0.78, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_EINPUT);
	ck_assert_ptr_nonnull(cause);
	bmc_cause_free(&cause);
}
END_TEST

START_TEST(test_transmittance_view_factor)
{
	struct bmc_thermal_rad r;
	double ratio, vf30;

	ck_assert_double_eq_tol(bmc_thermal_transmittance(0.0), 1.0, 1e-15);
	ck_assert_double_eq_tol(bmc_thermal_transmittance(1.0), 0.5 * (exp(-0.65) + exp(-0.095)), 1e-15);
	/* Sun overhead at sea level: air mass sqrt(1229 + 614^2) - 614 = 1.0008. */
	bmc_thermal_radiation(1.0, 1358.0, BMC_P0, 0.0, 0.3, 0.95, 288.15, &r);
	ck_assert_double_eq_tol(r.q_sun, 1358.0 * bmc_thermal_transmittance(sqrt(1229.0 + 614.0 * 614.0) - 614.0),
				1e-9);
	ck_assert_double_eq_tol(r.q_albedo, 0.3 * r.q_sun, 1e-9);
	ck_assert_double_eq_tol(r.view_factor, 0.5, 1e-12);                 /* (B8) on the ground */
	/* Ground IR, tau_atmIR = 1.716 - 0.5 (e^-0.65 + e^-0.095) = 1.0003 at the ground (Farley 24). */
	ck_assert_double_eq_tol(r.q_ir_planet, 0.95 * BMC_SIGMA * pow(288.15, 4) * (1.716 - 0.5 * (exp(-0.65) + exp(-0.095))),
				1e-9);
	ck_assert_double_eq_tol(r.q_ir_planet, 371.48, 0.01);
	/* (B8) at 30 km: 0.5 (1 - cos(asin(6371/6401))). */
	ratio = 6371000.0 / 6401000.0;
	vf30 = 0.5 * (1.0 - cos(asin(ratio)));
	bmc_thermal_radiation(0.5, 1358.0, 1197.0, 30000.0, 0.3, 0.95, 288.15, &r);
	ck_assert_double_eq_tol(r.view_factor, vf30, 1e-12);
	ck_assert_double_eq_tol(r.view_factor, 0.45165, 1e-4);
	/* Thin air aloft: the beam is nearly unattenuated. */
	ck_assert(r.q_sun > 0.97 * 1358.0);
	/* Below the dipped horizon (5.55 deg at 30 km) the Sun is set; just above it, not. */
	bmc_thermal_radiation(sin(-6.0 * BMC_PI / 180), 1358.0, 1197.0, 30000.0, 0.3, 0.95, 288.15, &r);
	ck_assert_double_eq_tol(r.q_sun, 0.0, 1e-12);
	ck_assert_double_eq_tol(r.q_albedo, 0.0, 1e-12);
	bmc_thermal_radiation(sin(-5.0 * BMC_PI / 180), 1358.0, 1197.0, 30000.0, 0.3, 0.95, 288.15, &r);
	ck_assert(r.q_sun > 0.0);
	ck_assert_double_eq_tol(r.q_albedo, 0.0, 1e-12);
}
END_TEST

START_TEST(test_fluxes_by_hand)
{
	struct bmc_thermal_film f;
	struct bmc_thermal_rad r;
	struct bmc_thermal_air a;
	struct bmc_thermal_geom g;
	struct bmc_thermal_q q;
	double tf = 241.3, tgas = 236.9, d, re, ra, pr, nuf, hfree, hforced, x;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	mis.thermal.model = BMC_THERMAL_THESIS;
	bmc_thermal_film_init(&mis, &f, NULL);
	bmc_thermal_radiation(0.6, 1358.0, 5474.9, 20000.0, 0.3, 0.95, 288.15, &r);
	a.t_air_k = 216.65;
	a.p_pa = 5474.9;
	a.rho_air = 0.088035;
	a.mu_air = 1.4216e-5;
	a.k_air = 0.019535;
	a.g = 9.7457;
	a.speed_ms = 4.2;
	a.k_gas = 0.12;
	a.pr_gas = 0.67;
	a.rho_gas = 5474.9 / (2078.5 * tgas);
	g.r_max = 4.1;
	g.a_top = BMC_PI * 4.1 * 4.1;
	g.a_surf = 220.0;
	g.a_eff = 260.0;
	bmc_thermal_fluxes(&f, &r, &a, &g, tf, tgas, &q);
	/* (B1), (B7) as printed. */
	ck_assert_double_eq_tol(q.sun, 0.05 * g.a_top * (0.825 + 0.175 * 0.36) * r.q_sun * f.fac_vis, 1e-9);
	ck_assert_double_eq_tol(q.ir_out, BMC_SIGMA * 0.15 * 220.0 * 2 * pow(tf, 4), 1e-9);
	ck_assert_double_eq_tol(q.ir_film, BMC_SIGMA * 0.15 * 0.15 * 220.0 * pow(tf, 4) * (1 + f.r_eff_ir), 1e-9);
	ck_assert_double_eq_tol(q.ir_planet, 0.15 * 220.0 * r.q_ir_planet * f.fac_ir * r.view_factor, 1e-9);
	/* (B9) forced: k/(2 r)(2 + 0.41 Re^0.55); free: Kreith's sphere; external = max. */
	d = 8.2;
	re = a.rho_air * 4.2 * d / a.mu_air;
	hforced = a.k_air / d * (2 + 0.41 * pow(re, 0.55));
	pr = a.mu_air * BMC_CP_AIR / a.k_air;
	x = 0.5 * (tf + 216.65);
	ra = pr * a.g * (tf - 216.65) * d * d * d / (x * pow(a.mu_air / (a.p_pa / (BMC_R_AIR * x)), 2));
	nuf = ra < 1.5e8 ? 2 + 0.6 * pow(ra, 0.25) : 0.1 * pow(ra, 0.34);
	hfree = nuf * a.k_air / d;
	ck_assert_double_eq_tol(q.hc_ext, fmax(hfree, hforced), 1e-9 * fmax(hfree, hforced));
	ck_assert_double_eq_tol(q.ext, (216.65 - tf) * 260.0 * q.hc_ext, 1e-6);
	/* (B9) internal, with mu_air as printed. */
	x = 0.13 * 0.12 * cbrt(a.rho_gas * a.rho_gas * a.g * (tf - tgas) * 0.67 / (tgas * a.mu_air * a.mu_air));
	ck_assert_double_eq_tol(q.hc_int, x, 1e-12);
	ck_assert_double_eq_tol(q.in, (tf - tgas) * 260.0 * x, 1e-9);
	ck_assert_double_eq_tol(q.film_net, q.sun + q.albedo + q.ir_planet + q.ir_film + q.ext - q.in - q.ir_out,
				1e-9);
	ck_assert(q.ir_sky == 0.0);
	ck_assert(q.diffuse == 0.0);
}
END_TEST

/* The slope of the film's net heat flow against its temperature, against central differences of
 * the flows themselves (both models; free and forced convection; film above and below the air),
 * and the quasi-steady film: its balance has no net flow, its time constant is c / -slope, and
 * with a rate r it sits tau r below the balance, where the net flow is c r to first order. */
START_TEST(test_film_slope_and_balance)
{
	static const double speeds[] = { 0.0, 4.2, 30.0 }, films[] = { 205.0, 241.3, 290.0 };
	struct bmc_thermal_film f;
	struct bmc_thermal_rad r;
	struct bmc_thermal_air a;
	struct bmc_thermal_geom g;
	struct bmc_thermal_q q, qp, qm, qb;
	struct bmc_thermal_qs qs;
	double tgas = 236.9, t, cap = 1800.0, rate = -0.016, h = 1e-3;
	int model, i, j;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	for (model = 0; model < 2; model++) {
		mis.thermal.model = model ? BMC_THERMAL_THESIS : BMC_THERMAL_CORRECTED;
		bmc_thermal_film_init(&mis, &f, NULL);
		bmc_thermal_radiation(0.6, 1358.0, 5474.9, 20000.0, 0.3, 0.95, 288.15, &r);
		a.t_air_k = 216.65;
		a.p_pa = 5474.9;
		a.rho_air = 0.088035;
		a.mu_air = 1.4216e-5;
		a.k_air = 0.019535;
		a.g = 9.7457;
		a.k_gas = 0.12;
		a.pr_gas = 0.67;
		a.rho_gas = 5474.9 / (2078.5 * tgas);
		g.r_max = 4.1;
		g.a_top = BMC_PI * 4.1 * 4.1;
		g.a_surf = 220.0;
		g.a_eff = 260.0;
		for (i = 0; i < 3; i++) {
			a.speed_ms = speeds[i];
			for (j = 0; j < 3; j++) {
				double fd;

				bmc_thermal_fluxes(&f, &r, &a, &g, films[j], tgas, &q);
				bmc_thermal_fluxes(&f, &r, &a, &g, films[j] + h, tgas, &qp);
				bmc_thermal_fluxes(&f, &r, &a, &g, films[j] - h, tgas, &qm);
				fd = (qp.film_net - qm.film_net) / (2 * h);
				ck_assert_msg(q.dnet_dtf < 0, "slope %g", q.dnet_dtf);
				ck_assert_msg(fabs(q.dnet_dtf - fd) < 1e-4 * fabs(fd), "model %d speed %g film %g: "
					      "slope %.9g, differences %.9g", model, speeds[i], films[j],
					      q.dnet_dtf, fd);
			}
			t = bmc_thermal_film_quasi_steady(&f, &r, &a, &g, tgas, 300.0, cap, 0.0, &qb, &qs);
			ck_assert_double_eq_tol(t, qs.t_balance, 1e-12);
			bmc_thermal_fluxes(&f, &r, &a, &g, qs.t_balance, tgas, &q);
			/* within BMC_THERMAL_BALANCE_TOL_K of the root */
			ck_assert_msg(fabs(q.film_net) < BMC_THERMAL_BALANCE_TOL_K * fabs(q.dnet_dtf),
				      "net %g W at the balance", q.film_net);
			ck_assert_double_eq_tol(qs.tau, cap / -q.dnet_dtf, 1e-3 * qs.tau); /* at the last iterate */
			/* the balance's sensitivity to the gas temperature, against a moved balance */
			{
				struct bmc_thermal_qs q2;

				bmc_thermal_film_quasi_steady(&f, &r, &a, &g, tgas + 0.01, qs.t_balance, cap,
							      0.0, &qb, &q2);
				ck_assert_msg(fabs((q2.t_balance - qs.t_balance) / 0.01 - qs.dtb_dtgas) <
					      0.02 * qs.dtb_dtgas + 1e-6, "dT_b/dT_gas %g, moved %g",
					      qs.dtb_dtgas, (q2.t_balance - qs.t_balance) / 0.01);
			}
			t = bmc_thermal_film_quasi_steady(&f, &r, &a, &g, tgas, qs.t_balance - 3.0, cap,
							  rate, &qb, &qs);
			ck_assert_double_eq_tol(t, qs.t_balance - qs.tau * rate, 1e-9);
			bmc_thermal_fluxes(&f, &r, &a, &g, t, tgas, &qb);
			ck_assert_msg(fabs(qb.film_net - cap * rate) < 0.02 * fabs(cap * rate),
				      "net %g W, c r = %g W", qb.film_net, cap * rate);
			ck_assert_double_eq_tol(qs.in, qb.in, 1e-9 * fabs(qb.in) + 1e-12);
		}
	}
}
END_TEST

/* The corrected model's energy balance at float (Table 1, 11:00 local: 30182 m, 1140 Pa, air
 * 226.7 K, Sun 66.4 deg up), every term computed here from its formula, by hand. */
START_TEST(test_float_balance_corrected)
{
	struct bmc_thermal_film f;
	struct bmc_thermal_rad r;
	struct bmc_thermal_air a;
	struct bmc_thermal_geom g;
	struct bmc_thermal_q q;
	const double tair = 226.7, p = 1140.0, z = 30182.0, tf = 262.0, tgas = 261.5, i0 = 1316.0;
	double se = sin(66.4 * BMC_PI / 180.0), pr = p / 101325.0, am, tr, qsun, qalb, qir, qsky,
	       qdif, vf, ratio, fvis, fir, aproj, mu_he, x, hint, net, rhe;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, NULL), BMC_OK);
	bmc_thermal_radiation(se, i0, p, z, 0.3, 0.95, 288.15, &r);
	a.t_air_k = tair;
	a.p_pa = p;
	a.rho_air = p / (287.053 * tair);
	a.mu_air = 1.458e-6 * pow(tair, 1.5) / (tair + 110.4);
	a.k_air = 0.0204;
	a.g = 9.7152;
	a.speed_ms = 0.3;
	a.k_gas = 0.144 * pow(tgas / 273.15, 0.7);
	a.pr_gas = 0.67;
	rhe = p / (2078.5 * tgas);
	a.rho_gas = rhe;
	g.r_max = 7.5;
	g.a_top = BMC_PI * 7.5 * 7.5;
	g.a_surf = 597.6;
	g.a_eff = 597.6;
	bmc_thermal_fluxes(&f, &r, &a, &g, tf, tgas, &q);

	/* The environment: Kreith's air mass and transmittance, (B8), (B10), sky IR, diffuse. */
	am = pr * (sqrt(1229.0 + pow(614.0 * se, 2)) - 614.0 * se);
	tr = 0.5 * (exp(-0.65 * am) + exp(-0.095 * am));
	qsun = i0 * tr;
	qalb = 0.3 * qsun * se;
	qir = 0.95 * 5.670374419e-8 * pow(288.15, 4) * (1.716 - 0.5 * (exp(-0.65 * pr) + exp(-0.095 * pr)));
	qsky = 300.0 - 0.03 * z > 50.0 ? 300.0 - 0.03 * z : 50.0;
	qdif = 0.5 * i0 * se * (1.0 - tr) / (1.0 - 1.4 * log(tr));
	ratio = 6371000.0 / (6371000.0 + z);
	vf = 0.5 * (1.0 - cos(asin(ratio)));
	/* Multiple reflection: r = 0.07 in both bands. */
	fvis = 1.0 + 0.88 * (1.0 + 0.07 / 0.93);
	fir = 1.0 + 0.78 * (1.0 + 0.07 / 0.93);
	aproj = g.a_top * (0.9125 + 0.0875 * cos(BMC_PI - 2.0 * asin(se)));
	ck_assert_double_eq_tol(q.sun, 0.05 * aproj * qsun * fvis, 1e-9 * q.sun);
	ck_assert_double_eq_tol(q.albedo, 0.05 * 597.6 * qalb * fvis * vf, 1e-9 * q.albedo);
	ck_assert_double_eq_tol(q.ir_planet, 0.15 * 597.6 * qir * fir * vf, 1e-9 * q.ir_planet);
	ck_assert_double_eq_tol(q.ir_sky, 0.15 * 597.6 * qsky * fir * (1.0 - vf), 1e-9 * q.ir_sky);
	ck_assert_double_eq_tol(q.diffuse, 0.05 * 597.6 * qdif * fvis * (1.0 - vf), 1e-9 * q.diffuse);
	ck_assert_double_eq_tol(q.ir_film, 5.670374419e-8 * 0.15 * 0.15 * 597.6 * pow(tf, 4) / 0.93,
				1e-9 * q.ir_film);
	ck_assert_double_eq_tol(q.ir_out, 2.0 * 5.670374419e-8 * 0.15 * 597.6 * pow(tf, 4), 1e-9 * q.ir_out);
	/* Internal: helium's own viscosity, Sutherland 1.870e-5 (T/273.15)^1.5 (273.15 + 79.4)/(T + 79.4). */
	mu_he = 1.870e-5 * pow(tgas / 273.15, 1.5) * (273.15 + 79.4) / (tgas + 79.4);
	x = rhe * rhe * a.g * (tf - tgas) * 0.67 / (tgas * mu_he * mu_he);
	hint = 0.13 * a.k_gas * cbrt(x);
	ck_assert_double_eq_tol(q.hc_int, hint, 1e-9 * hint);
	ck_assert_double_eq_tol(q.in, (tf - tgas) * 597.6 * hint, 1e-9 * q.in);
	/* The balance: the terms add to the numerator of (10). */
	net = q.sun + q.albedo + q.ir_planet + q.ir_sky + q.diffuse + q.ir_film +
	      (tair - tf) * 597.6 * q.hc_ext - q.in - q.ir_out;
	ck_assert_double_eq_tol(q.film_net, net, 1e-9 * fabs(q.ir_out));
	/* The thesis model's albedo at the same point is larger by 1/ViewFactor (B2 as printed). */
	mis.thermal.model = BMC_THERMAL_THESIS;
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, NULL), BMC_OK);
	{
		struct bmc_thermal_q qt;

		bmc_thermal_fluxes(&f, &r, &a, &g, tf, tgas, &qt);
		ck_assert_double_eq_tol(qt.albedo * vf, q.albedo, 1e-9 * q.albedo);
	}
}
END_TEST

/* A member's film: the reflectivities stay, alpha_IR follows epsilon, limits hold. */
START_TEST(test_film_vary)
{
	struct bmc_thermal_film b, f;
	double amax, emax;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	ck_assert_int_eq(bmc_thermal_film_init(&mis, &b, NULL), BMC_OK);
	bmc_thermal_film_vary(&b, 0.08, 0.20, &f);
	ck_assert_double_eq_tol(1.0 - f.alpha - f.tau, 0.07, 1e-12);
	ck_assert_double_eq_tol(f.alpha_ir, 0.20, 1e-12);
	ck_assert_double_eq_tol(1.0 - f.alpha_ir - f.tau_ir, 0.07, 1e-12);
	ck_assert_double_eq_tol(f.fac_vis, 1.0 + 0.85 / 0.93, 1e-12);
	bmc_thermal_film_limits(&b, &amax, &emax);
	ck_assert_double_eq_tol(amax, 0.93, 1e-12);
	ck_assert_double_eq_tol(emax, 0.93, 1e-12);
	bmc_thermal_film_vary(&b, 2.0, 2.0, &f);
	ck_assert(f.tau >= 0.0 && f.tau_ir >= 0.0 && f.alpha <= 0.93 + 1e-12);
	/* The nominal values give the film back exactly. */
	bmc_thermal_film_vary(&b, b.alpha, b.eps, &f);
	ck_assert(memcmp(&f, &b, sizeof f) == 0);
}
END_TEST

/* Heat capacity: the whole envelope (thesis), the bubble's share (corrected). */
START_TEST(test_heat_capacity)
{
	struct bmc_thermal_film f;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	bmc_thermal_film_init(&mis, &f, NULL);
	ck_assert_double_eq_tol(bmc_thermal_heat_capacity(&f, 11.2, 38.9, 597.6),
				2092.0 * 11.2 * 38.9 / 597.6, 1e-9);
	ck_assert_double_eq_tol(bmc_thermal_heat_capacity(&f, 11.2, 597.6, 597.6), 2092.0 * 11.2, 1e-9);
	mis.thermal.model = BMC_THERMAL_THESIS;
	bmc_thermal_film_init(&mis, &f, NULL);
	ck_assert_double_eq_tol(bmc_thermal_heat_capacity(&f, 11.2, 38.9, 597.6), 2092.0 * 11.2, 1e-9);
	/* Sutherland's helium and hydrogen at their reference point. */
	ck_assert_double_eq_tol(bmc_thermal_gas_viscosity(BMC_GAS_HELIUM, 273.15), 1.870e-5, 1e-12);
	ck_assert_double_eq_tol(bmc_thermal_gas_viscosity(BMC_GAS_HYDROGEN, 273.15), 8.411e-6, 1e-12);
}
END_TEST

START_TEST(test_equilibrium_limits)
{
	struct bmc_thermal_film f;
	struct bmc_thermal_rad r;
	struct bmc_thermal_air a = { 250.0, 30000.0, 0.418, 1.6e-5, 0.0223, 9.78, 0.0, 0.13, 0.67, 0.06 };
	struct bmc_thermal_geom g = { 3.0, BMC_PI * 9.0, 110.0, 120.0 };
	struct bmc_thermal_q q;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	bmc_thermal_film_init(&mis, &f, NULL);
	/* Everything at one temperature, no Sun: only radiation moves heat; no convection at all. */
	bmc_thermal_radiation(-0.5, 1358.0, 30000.0, 9000.0, 0.3, 0.95, 250.0, &r);
	bmc_thermal_fluxes(&f, &r, &a, &g, 250.0, 250.0, &q);
	ck_assert_double_eq_tol(q.ext, 0.0, 1e-12);
	ck_assert_double_eq_tol(q.in, 0.0, 1e-12);
	ck_assert_double_eq_tol(q.sun, 0.0, 1e-12);
	/* Still air, tiny temperature difference: Nu -> 2, conduction from a sphere (to Ra^0.25). */
	bmc_thermal_fluxes(&f, &r, &a, &g, 250.0 + 1e-12, 250.0, &q);
	ck_assert(q.hc_ext >= 2.0 * a.k_air / 6.0);
	ck_assert_double_eq_tol(q.hc_ext, 2.0 * a.k_air / 6.0, 0.1 * 2.0 * a.k_air / 6.0);
}
END_TEST

START_TEST(test_gas_props)
{
	double k, pr;

	bmc_thermal_gas_props(BMC_GAS_HELIUM, 273.15, &k, &pr);
	/* PHYSICS-REFERENCE 1.7 [R]: helium 0.144 W/(m K) at 273.15 K, ~T^0.7, Pr 0.67. */
	ck_assert_double_eq_tol(k, 0.144, 1e-12);
	ck_assert_double_eq_tol(pr, 0.67, 1e-12);
	bmc_thermal_gas_props(BMC_GAS_HELIUM, 2 * 273.15, &k, &pr);
	ck_assert_double_eq_tol(k, 0.144 * pow(2.0, 0.7), 1e-12);
	/* Incropera, Table A.4: hydrogen 0.168 W/(m K) at 273.15 K, ~T^0.8, Pr 0.70. */
	bmc_thermal_gas_props(BMC_GAS_HYDROGEN, 273.15, &k, &pr);
	ck_assert_double_eq_tol(k, 0.168, 1e-12);
	ck_assert_double_eq_tol(pr, 0.70, 1e-12);
	bmc_thermal_gas_props(BMC_GAS_HYDROGEN, 2 * 273.15, &k, &pr);
	ck_assert_double_eq_tol(k, 0.168 * pow(2.0, 0.8), 1e-12);
	/* The gas table: R = R* / M (8.314462618 J/(mol K); M 4.002602 and 2.01588 g/mol) within
	 * 0.1% (Farley's helium 2078.5 is 0.06% above 2077.26). */
	ck_assert_double_eq_tol(bmc_gas_props(BMC_GAS_HELIUM)->r, 8.314462618 / 0.004002602, 2.1);
	ck_assert_double_eq_tol(bmc_gas_props(BMC_GAS_HYDROGEN)->r, 8.314462618 / 0.00201588, 4.1);
	ck_assert(bmc_gas_props(BMC_GAS_HELIUM)->cp ==
		  bmc_gas_props(BMC_GAS_HELIUM)->cv + bmc_gas_props(BMC_GAS_HELIUM)->r);
	ck_assert(bmc_gas_props(BMC_GAS_HYDROGEN)->cp ==
		  bmc_gas_props(BMC_GAS_HYDROGEN)->cv + bmc_gas_props(BMC_GAS_HYDROGEN)->r);
	/* A monatomic gas: gamma 5/3; hydrogen, diatomic, about 1.4. */
	ck_assert_double_eq_tol(bmc_gas_props(BMC_GAS_HELIUM)->gamma, 5.0 / 3.0, 1e-12);
	ck_assert_double_eq_tol(bmc_gas_props(BMC_GAS_HYDROGEN)->gamma, 1.40, 0.01);
}
END_TEST

START_TEST(test_intake_model)
{
	/* The stages' (B6) from the second-order model about t_s against the full formula, helium
	 * and hydrogen, 180-330 K, within +-1% of t_s (more than a step moves the gas): the
	 * dropped third order of the group is below 35 |u|^3, a third of that after the cube root,
	 * so the model is within 35/3 |u|^3 (1.2e-5 at u = 1%) plus rounding. */
	static const int gases[2] = { BMC_GAS_HELIUM, BMC_GAS_HYDROGEN };
	struct bmc_thermal_film f;
	struct bmc_thermal_intake_model im;
	char *cause = NULL;
	double worst = 0.0;

	film_props(0.05, 0.88, 0.15, 0.78, 0.15);
	mis.thermal.model = BMC_THERMAL_CORRECTED;
	for (int gi = 0; gi < 2; gi++) {
		mis.balloon.gas = gases[gi];
		ck_assert_int_eq(bmc_thermal_film_init(&mis, &f, &cause), BMC_OK);
		ck_assert_int_eq(f.gas, gases[gi]);
		for (double ts = 180.0; ts <= 330.0; ts += 30.0) {
			double r = bmc_gas_props(f.gas)->r, k, pr;

			bmc_thermal_gas_props(f.gas, ts, &k, &pr);
			bmc_thermal_intake_model_init(&f, r, ts, pr, &im);
			for (double u = -0.01; u <= 0.0100001; u += 0.0025) {
				struct bmc_thermal_air a;
				struct bmc_thermal_geom g;
				double tg = ts * (1.0 + u), p = 1170.0, full, model, rel;

				memset(&a, 0, sizeof a);
				memset(&g, 0, sizeof g);
				a.k_gas = k;
				a.pr_gas = pr;
				a.g = 9.71;
				a.rho_gas = p / (r * tg);
				g.a_eff = 480.0;
				full = bmc_thermal_gas_intake(&f, &a, &g, tg, tg + 7.5, 0.0);
				model = bmc_thermal_intake_model_eval(&im, k, 480.0, p, 9.71, tg, tg + 7.5);
				ck_assert(full > 0);
				rel = fabs(model / full - 1.0);
				if (rel > worst)
					worst = rel;
				ck_assert_msg(rel <= 35.0 / 3.0 * fabs(u * u * u) + 1e-14,
					      "gas %d, t_s %g K, u %g: the model is %g off", gases[gi], ts,
					      u, rel);
			}
		}
	}
	ck_assert_msg(worst > 1e-7, "the comparison saw no difference at all (%g)", worst);
}
END_TEST

int
main(void)
{
	Suite *s = suite_create("thermal");
	TCase *tc = tcase_create("core");

	tcase_add_test(tc, test_film_series);
	tcase_add_test(tc, test_transmittance_view_factor);
	tcase_add_test(tc, test_fluxes_by_hand);
	tcase_add_test(tc, test_film_slope_and_balance);
	tcase_add_test(tc, test_equilibrium_limits);
	tcase_add_test(tc, test_gas_props);
	tcase_add_test(tc, test_float_balance_corrected);
	tcase_add_test(tc, test_film_vary);
	tcase_add_test(tc, test_heat_capacity);
	tcase_add_test(tc, test_intake_model);
	suite_add_tcase(s, tc);
	return bmc_test_run(s);
}
