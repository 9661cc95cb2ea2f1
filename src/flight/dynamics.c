/* The right-hand side of a flight: eqs. (3)-(10) with Appendix B's heat flows, for each dynamics
 * (enum bmc_dynamics) of the balloon and of the payload under its parachute, and the kinematic
 * model.
 *
 * Equations of motion (8): m_v dV/dt = F_b - m_total g e_z + D, D = 1/2 rho Cd A_top |V_rel| V_rel,
 * V_rel = V_wind - V (3), m_v = m_total + C_virtual rho V (7). The thesis writes
 * Drag_z = Drag |V_relz|/|V_rel| (4), (6); we use the signed component V_relz/|V_rel| so the drag
 * always opposes the relative motion (with the absolute value a descending balloon would be pushed
 * down by its own drag).
 *
 * The drag relaxes the velocity to its balance with the relaxation time tau = m_v / (k |V_rel|),
 * k = 1/2 rho Cd A_top: 2-10 s in the ascent and the descent, far below the ~100 s steps the rest
 * of the state allows (an explicit integrator would be held at ~3 tau), but minutes at float, where
 * |V_rel| is small and the balloon is an underdamped oscillator in the vertical. So the default,
 * BMC_DYN_ADAPTIVE, switches between
 *  - eq. (8) in full (vx, vy, vz as states) while tau > TAU_UP_S s (until it falls below TAU_DOWN_S):
 *    the float; and from launch (from rest) and from the cut-down (the payload starts with the
 *    balloon's velocity) until vz is within SETTLED of its quasi-steady value;
 *  - its singular-perturbation reduction otherwise: the velocity is the balance of (8) plus the
 *    first-order correction m_v dV/dt, dV/dt taken along the path: horizontally the wind's rate of
 *    change (shear times vz, horizontal gradient times the wind, tendency; the weather returns the
 *    gradients), V = U - m_v dU/dt / (k s); vertically the rate of change of the quasi-steady vz
 *    (from the gas's heating and expansion, the air's density and gravity; for the parachute the
 *    deceleration into denser air), in the balance k s (vz - w) = F - m_v dvz/dt. s = |V_rel|
 *    solves both balances at once in closed form (qs_solve).
 * Measured on the default mission (real GFS, 200 members varying lift, drag, volume and the wind):
 * the reduction at a tight tolerance lies 2.4 m (median) from eq. (8) in full at a tight tolerance;
 * at the default tolerance 19 m median, 43 m 95th percentile, with 300 steps and 2060
 * right-hand sides a flight (eq. (8) in full: 3240 steps, 20200). BMC_DYN_QUASI_STEADY is the
 * zeroth order alone (the wind-following model of the peers: 0.5-0.6 km off after 5 h).
 *
 * In the zeroth-order model the law k sqrt(v^2 + eps^2) v = F is smooth through F = 0 (the float).
 *
 * Gas energy: dT_g/dt = Q_int/(c_p M) + ((gamma-1)/gamma) (T_g/P) dP/dt with dP/dt = -rho_air g vz.
 * It is eq. (9) rewritten with rho_g = P/(R T_g): (9) gives dT (1 + (gamma-1)) = Q/(c_v M) dt +
 * (gamma-1) T dP/P, and gamma c_v = c_p. It holds per unit mass of the gas that stays, so venting and
 * the valve need no extra term.
 *
 * Film energy (10): c_f m_f dT_f/dt = Q_net(T_f). Its time constant tau_f = c_f m_f / -(dQ_net/dT_f)
 * is 3-6 s low in the ascent in the corrected model (only the inflated bubble's film takes the heat)
 * and ~24 s at float, far below the steps the rest allows, so the adaptive and quasi-steady
 * dynamics (not full) carry T_f as a state only while tau_f > TAU_FILM_DOWN_S (and after launch,
 * until the film has reached its balance), and otherwise its singular-perturbation reduction to
 * first order: T_f = T_b - tau_f dT_b/dt, T_b the root of Q_net = 0 (Newton's method in
 * bmc_thermal_film_quasi_steady), dT_b/dt the derivative of the parabola through T_b at the last
 * three accepted step ends (smooth in t within a step; a function of the flight's own history, so
 * the flight stays a function of its inputs). Measured on the default mission (bench, 1,000
 * members against eq. (8) in full with the film a state at 1000x tighter tolerance): median
 * landing error 15.2 -> 15.4 m, 95th percentile 35.5 -> 31.9 m, steps 620 -> 247 and right-hand
 * sides 3950 -> 1710 a flight; with T_b alone (zeroth order) 119 m and 257 m.
 *
 * Venting (instant model, PHYSICS-REFERENCE 3.1): the free volume M R T_g / P beyond
 * V_max = V_design * volume_factor leaves at once; M = P V_max / (R T_g). Otherwise M is conserved
 * (the valve aside). */
#include "config.h"

#include <math.h>
#include <stddef.h>

#include "base/constants.h"
#include "base/fastmath.h"
#include "base/geo.h"
#include "flight/flight.h"
#include "flight/flight_int.h"
#include "physics/envelope.h"
#include "physics/solar.h"
#include "physics/thermal.h"
#include "weather/atmosphere.h"
#include "weather/weather.h"

#define SUN_ANCHOR_S 3600.0     /* the ephemeris is interpolated between whole hours */
#define VZ_EPS 0.2             /* m/s: below it the quasi-steady drag law turns linear */
#define VZ_EPS4 (VZ_EPS * VZ_EPS * VZ_EPS * VZ_EPS)
/* Adaptive dynamics: the velocity states take over above TAU_UP_S of drag relaxation time and
 * hand back below TAU_DOWN_S; a transient (launch from rest, the payload's fall from the balloon's
 * speed) keeps the states until |vz - vz_qs| < SETTLED |vz_qs|. */
#define TAU_UP_S 20.0
#define TAU_DOWN_S 10.0
#define SETTLED 0.01
/* The reduction runs only while tau < TAU_UP_S, i.e. |V_rel| > m_v / (k TAU_UP_S) (metres per
 * second): its smoothing speed can be small, it only keeps the formulas finite. */
#define VZ_EPS_ADAPTIVE 0.01
/* The quasi-steady film takes over below TAU_FILM_DOWN_S of film time constant, once the film's
 * state is within FILM_SETTLED_K of it, and hands back above TAU_FILM_UP_S; its rate is renewed
 * over at least FILM_RATE_MIN_S. */
#define TAU_FILM_DOWN_S 30.0
#define TAU_FILM_UP_S 45.0
#define FILM_SETTLED_K 0.01
#define FILM_RATE_MIN_S 1.0

/* The air at the state's place and the local geometry. */
struct site {
	struct bmc_wx wx;
	double g;                /* gravity, m/s^2 */
	double slat, clat;       /* sine and cosine of the latitude */
	double klat, klon;       /* deg per metre north, east */
};

void
bmc_flight_geometry(const struct bmc_flight_ctx *c, double v, struct bmc_envelope_geometry *g)
{
	if (c->bub.shapes != NULL)
		bmc_envelope_shapes_geometry(&c->bub, v, g);
	else
		bmc_envelope_bubble_geometry(&c->bub, v, g);
}

/* The balloon's forces: eqs. (4), (5), (7) and the gas volume. */
struct forces {
	struct bmc_envelope_geometry geo;
	double v, vfree, meff, mtot, fnet, kd, mv;
};

/* The velocity used, m/s. */
struct vel {
	double x, y, z;
};

/* The quasi-steady drag balance k s V_rel = F with s = sqrt(|V_rel|^2 + eps^2): given the vertical
 * force b (N, up), the horizontal force magnitude a (N) and k (kg/m), returns s and sets *r, the
 * vertical relative velocity (m/s, up). Closed form: q = |V_rel|^2 solves q (q + eps^2) = (a^2 +
 * b^2) / k^2. eps > 0 keeps the slope finite through b = 0 (the float). */
static double
qs_solve(double kd, double b, double a, double eps, double *r)
{
	double ik = 1.0 / kd, x = b * ik, yy = a * ik, q2 = x * x + yy * yy, e2 = eps * eps, q, sp;

	q = 0.5 * (sqrt(e2 * e2 + 4.0 * q2) - e2);
	sp = sqrt(q + e2);
	*r = sp > 0 ? x / sp : 0.0;
	return sp;
}

static double
gravity(double z)
{
	double r = BMC_R0_EARTH / (BMC_R0_EARTH + z);

	return BMC_G0 * r * r;
}

/* sin(solar elevation) at t (s after launch) and the place (sin and cos of its latitude given):
 * bmc_solar_cos_zenith's formula with the ephemeris (and sin, cos of the declination) linear
 * between whole hours, the hour angle from the UTC day's start without a fmod. */
static double
sun_sin_elv(struct bmc_flight_ctx *c, double t, double slat, double clat, double lon, double *i0)
{
	double ta = c->t0 + t, k = floor(ta / SUN_ANCHOR_S), f, eot, dist, sd, cd, ha;

	if (k != c->sun_k) {
		bmc_solar_ephemeris(k * SUN_ANCHOR_S, &c->sun_a);
		bmc_solar_ephemeris((k + 1) * SUN_ANCHOR_S, &c->sun_b);
		c->sd_a = sin(c->sun_a.declination_rad);
		c->cd_a = cos(c->sun_a.declination_rad);
		c->sd_b = sin(c->sun_b.declination_rad);
		c->cd_b = cos(c->sun_b.declination_rad);
		c->day0 = 86400.0 * floor(k * SUN_ANCHOR_S / 86400.0);
		c->sun_k = k;
	}
	f = ta / SUN_ANCHOR_S - k;
	eot = c->sun_a.eot_min + f * (c->sun_b.eot_min - c->sun_a.eot_min);
	dist = c->sun_a.distance_au + f * (c->sun_b.distance_au - c->sun_a.distance_au);
	sd = c->sd_a + f * (c->sd_b - c->sd_a);
	cd = c->cd_a + f * (c->cd_b - c->cd_a);
	*i0 = BMC_SOLAR_CONSTANT / (dist * dist);
	/* true solar time in minutes / 4 - 180 = the hour angle in degrees */
	ha = (((ta - c->day0) / 60.0 + eot + 4.0 * lon) / 4.0 - 180.0) * (BMC_PI / 180.0);
	return slat * sd + clat * cd * cos(ha);
}

/* Samples the weather at the state; nonzero (and the failure recorded) outside the data. */
static int
site_at(struct bmc_flight_ctx *c, double t, const double *y, struct site *s)
{
	const struct bmc_wx *wx = &s->wx;
	double e2 = BMC_WGS84_F * (2.0 - BMC_WGS84_F), w2, w, rn, rm;

	if (bmc_weather_sample(c->w, c->pert, &c->cur, y[LAT], y[LON], y[Z], c->t0 + t, &s->wx) != 0 ||
	    !(wx->density_kgm3 > 0) || !(wx->pressure_pa > 0)) {
		c->fail = BMC_END_LEFT_DATA;
		c->fail_lat = y[LAT];
		c->fail_lon = y[LON];
		c->fail_z = y[Z];
		c->fail_t = c->t0 + t;
		return -1;
	}
	if (c->bias_e != 0.0 || c->bias_n != 0.0) {
		s->wx.u_ms += c->bias_e;
		s->wx.v_ms += c->bias_n;
	}
	s->g = gravity(y[Z]);
	/* bmc_geo_rates's radii of curvature, with the latitude's sine and cosine kept for the Sun */
	bmc_sincos(y[LAT] * (BMC_PI / 180.0), &s->slat, &s->clat);
	w2 = 1.0 - e2 * s->slat * s->slat;
	w = sqrt(w2);
	rn = BMC_WGS84_A / w;
	rm = BMC_WGS84_A * (1.0 - e2) / (w2 * w);
	s->klat = (180.0 / BMC_PI) / (rm + y[Z]);
	s->klon = (180.0 / BMC_PI) / ((rn + y[Z]) * (fabs(s->clat) < 1e-12 ? 1e-12 : s->clat));
	return 0;
}

/* The wind's rate of change along a path climbing at vz: tendency, shear and horizontal
 * gradient times the wind. */
static void
wind_rate(const struct site *s, double vz, double *ahx, double *ahy)
{
	const struct bmc_wx *wx = &s->wx;

	*ahx = wx->du_dt + wx->du_dz * vz + wx->du_dlat * s->klat * wx->v_ms + wx->du_dlon * s->klon * wx->u_ms;
	*ahy = wx->dv_dt + wx->dv_dz * vz + wx->dv_dlat * s->klat * wx->v_ms + wx->dv_dlon * s->klon * wx->u_ms;
}

/* The payload under its parachute, eq. (8) in full. */
static void
descent_full(const struct site *s, double mass, double kd, const double *y, double *f,
	     struct bmc_flight_aux *ax, struct vel *v)
{
	const struct bmc_wx *wx = &s->wx;
	double vx = y[VX] - wx->u_ms, vy = y[VY] - wx->v_ms, vz = y[VZ] - wx->w_ms, speed;

	speed = sqrt(vx * vx + vy * vy + vz * vz);
	f[VX] = -kd * speed * vx / mass;
	f[VY] = -kd * speed * vy / mass;
	f[VZ] = -s->g - kd * speed * vz / mass;
	ax->tau = mass / (kd * (speed > 1e-3 ? speed : 1e-3));
	ax->vz_qs = wx->w_ms - sqrt(mass * s->g / kd);
	v->x = y[VX];
	v->y = y[VY];
	v->z = y[VZ];
}

/* The payload's reduced dynamics to first order: the terminal speed vt ~ sqrt(g / rho) falls
 * with height, so the payload decelerates by vz dvt/dz; the horizontal lag follows the wind. */
static void
descent_reduced(const struct site *s, double mass, double kd, const double *y,
		struct bmc_flight_aux *ax, struct vel *v)
{
	const struct bmc_wx *wx = &s->wx;
	double vt = sqrt(mass * s->g / kd), vz0 = wx->w_ms - vt, dlnrho, az, ahx, ahy, r, speed;

	dlnrho = -s->g / (BMC_R_AIR * wx->temperature_k) - wx->dtemp_dz / wx->temperature_k;
	az = -vt * 0.5 * (-2.0 / (BMC_R0_EARTH + y[Z]) - dlnrho) * vz0;
	wind_rate(s, vz0, &ahx, &ahy);
	speed = qs_solve(kd, -mass * (s->g + az), mass * sqrt(ahx * ahx + ahy * ahy), 0.0, &r);
	v->z = wx->w_ms + r;
	v->x = wx->u_ms - mass * ahx / (kd * speed);
	v->y = wx->v_ms - mass * ahy / (kd * speed);
	ax->tau = mass / (kd * speed);
}

/* The payload's descent in each dynamics. */
static void
descent(const struct bmc_flight_ctx *c, const struct site *s, const double *y, double *f,
	struct bmc_flight_aux *ax, struct vel *v)
{
	double mass = c->m_payload, kd = 0.5 * s->wx.density_kgm3 * c->cda_descent;

	if (c->dyn) {
		descent_full(s, mass, kd, y, f, ax, v);
	} else if (c->mode == BMC_DYN_QUASI_STEADY) {
		v->x = s->wx.u_ms;
		v->y = s->wx.v_ms;
		v->z = s->wx.w_ms - bmc_descent_speed(c->m, mass, s->wx.density_kgm3, s->g);
	} else {
		descent_reduced(s, mass, kd, y, ax, v);
	}
}

/* The kinematic model: the wind and the profile's vertical speed. */
static void
kinematic(const struct bmc_flight_ctx *c, const struct site *s, const double *y, struct vel *v)
{
	v->x = s->wx.u_ms;
	v->y = s->wx.v_ms;
	v->z = c->floating_kin ? 0.0 : bmc_kinematic_ascent_rate(c->m, y[Z]);
}

/* The gas volume from the ideal gas law, capped by the envelope (instant venting), the shape,
 * the net force (5), the drag factor (4) and the virtual mass (7). */
static void
balloon_forces(const struct bmc_flight_ctx *c, const struct site *s, const double *y,
	       struct forces *fo, struct bmc_flight_aux *ax)
{
	const struct bmc_wx *wx = &s->wx;

	fo->meff = y[MG];
	fo->vfree = fo->meff * c->r_gas * y[TG] / wx->pressure_pa;
	if (fo->vfree > c->vmax) {
		fo->v = c->vmax;
		fo->meff = wx->pressure_pa * c->vmax / (c->r_gas * y[TG]);
	} else {
		fo->v = fo->vfree;
	}
	ax->m_eff = fo->meff;
	ax->volume = fo->v;
	bmc_flight_geometry(c, fo->v, &fo->geo);
	fo->mtot = c->m_film + c->m_payload + fo->meff;
	fo->fnet = (wx->density_kgm3 * fo->v - fo->mtot) * s->g;          /* (5) minus the weight */
	fo->kd = 0.5 * wx->density_kgm3 * c->cd * fo->geo.top_area_m2;   /* drag = kd |V_rel| V_rel, (4) */
	fo->mv = fo->mtot + c->cvm * wx->density_kgm3 * fo->v;           /* (7) */
}

/* The balloon, eq. (8) in full; returns |V_rel|. */
static double
balloon_full(const struct bmc_flight_ctx *c, const struct site *s, const struct forces *fo,
	     const double *y, double *f, struct bmc_flight_aux *ax, struct vel *v)
{
	const struct bmc_wx *wx = &s->wx;
	double rx = wx->u_ms - y[VX], ry = wx->v_ms - y[VY], rz = wx->w_ms - y[VZ], speed;
	double imv = 1.0 / fo->mv, ks;

	speed = sqrt(rx * rx + ry * ry + rz * rz);
	ks = fo->kd * speed * imv;
	f[VX] = ks * rx;                                       /* (8) with the signed components */
	f[VY] = ks * ry;
	f[VZ] = fo->fnet * imv + ks * rz;
	if (!c->inner) { /* tau and vz_qs serve the dynamics' switch at the step's end */
		ax->tau = fo->mv / (fo->kd * (speed > 1e-3 ? speed : 1e-3));
		if (c->mode == BMC_DYN_ADAPTIVE) {
			double r0;

			qs_solve(fo->kd, fo->fnet, 0.0, VZ_EPS_ADAPTIVE, &r0);
			ax->vz_qs = wx->w_ms + r0;
		}
	}
	v->x = y[VX];
	v->y = y[VY];
	v->z = y[VZ];
	return speed;
}

/* The balloon's zeroth order, smooth through F = 0 (the float): kd sqrt(v^2 + v_eps^2) v = F,
 * where the plain sqrt(|F|/kd) has an infinite slope that the error control cannot follow.
 * Returns the smoothed |V_rel|. */
static double
balloon_quasi_steady(const struct site *s, const struct forces *fo, struct vel *v)
{
	double x = fo->fnet / fo->kd, speed;

	v->x = s->wx.u_ms;
	v->y = s->wx.v_ms;
	speed = sqrt(0.5 * (sqrt(VZ_EPS4 + 4.0 * x * x) - VZ_EPS * VZ_EPS));
	v->z = s->wx.w_ms + (fo->fnet >= 0 ? speed : -speed);
	return sqrt(speed * speed + VZ_EPS * VZ_EPS);
}

/* The balloon's reduced dynamics, zeroth order (refined by balloon_reduced_first after the heat
 * flows); returns |V_rel|. */
static double
balloon_reduced_zeroth(const struct site *s, const struct forces *fo, struct vel *v)
{
	double r, speed;

	speed = qs_solve(fo->kd, fo->fnet, 0.0, VZ_EPS_ADAPTIVE, &r);
	v->z = s->wx.w_ms + r;
	v->x = s->wx.u_ms;
	v->y = s->wx.v_ms;
	return speed;
}

/* First order of the reduction: V_rel = m_v dV/dt / (k s). The vertical: m_v dvz/dt with dvz/dt
 * the rate of change of the quasi-steady r = sign(F) sqrt(|F| / k) along the path: from
 * r |r| = F / k, dr/dt = (dF/dt - F dln k/dt) / (2 k |r|), with dF/dt from the gas's temperature
 * (heat flow q_in and adiabatic expansion), the air's density and gravity. The horizontal:
 * V = U - m_v dU/dt / (k s). */
static void
balloon_reduced_first(const struct bmc_flight_ctx *c, const struct site *s, const struct forces *fo,
		      const double *y, double q_in, double speed, struct bmc_flight_aux *ax, struct vel *v)
{
	const struct bmc_wx *wx = &s->wx;
	double g = s->g, fnet = fo->fnet, kd = fo->kd, mv = fo->mv, meff = fo->meff;
	double rt = wx->temperature_k, vz0 = v->z, r, ahx, ahy;
	double dlnp = -g * vz0 / (BMC_R_AIR * rt);
	double dlnt = wx->dtemp_dz * vz0 / rt;
	double dlntg = q_in / (c->cp_gas * meff * y[TG]) + (c->gamma - 1.0) / c->gamma * dlnp;
	double dlnrho = dlnp - dlnt, dlng = -2.0 * vz0 / (BMC_R0_EARTH + y[Z]);
	double bm = wx->density_kgm3 * fo->v, dbm, dmg, dlnv, dlnk, dfdt, az;

	if (fo->vfree > c->vmax) {
		dlnv = 0.0;
		dbm = bm * dlnrho;
		dmg = meff * (dlnp - dlntg);
	} else {
		dlnv = dlntg - dlnp;
		dbm = bm * (dlntg - dlnt);
		dmg = 0.0;
	}
	dlnk = dlnrho + fo->geo.top_area_dlnv * dlnv;
	dfdt = g * (dbm - dmg) + fnet * dlng;
	az = (dfdt - fnet * dlnk) / (2.0 * kd * speed);
	wind_rate(s, vz0, &ahx, &ahy);
	speed = qs_solve(kd, fnet - mv * az, mv * sqrt(ahx * ahx + ahy * ahy), VZ_EPS_ADAPTIVE, &r);
	v->z = wx->w_ms + r;
	ax->tau = mv / (kd * speed);
	v->x = wx->u_ms - ax->tau * ahx;
	v->y = wx->v_ms - ax->tau * ahy;
}

/* The quasi-steady film's dT_b/dt, the derivative of the parabola through the anchors, as
 * film_ra + film_rb t (after a change of the anchors or of film_rate0). */
static void
film_rate_fit(struct bmc_flight_ctx *c)
{
	const double *tt = c->film_t, *b = c->film_b;
	double s12, s01;

	c->film_rb = 0.0;
	if (c->film_n < 2) {
		c->film_ra = c->film_rate0;
		return;
	}
	s12 = (b[2] - b[1]) / (tt[2] - tt[1]);
	c->film_ra = s12;
	if (c->film_n < 3)
		return;
	s01 = (b[1] - b[0]) / (tt[1] - tt[0]);
	c->film_rb = 2.0 * (s12 - s01) / (tt[2] - tt[0]);
	c->film_ra = s12 - 0.5 * c->film_rb * (tt[1] + tt[2]);
}

/* The quasi-steady film's dT_b/dt at t. */
static double
film_rate(const struct bmc_flight_ctx *c, double t)
{
	return c->film_ra + c->film_rb * t;
}

/* The step start's linear model of the quasi-steady film's balance T_b at (t, T_gas, T_air). */
static double
film_guess(const struct bmc_flight_ctx *c, double t, double t_gas, double t_air)
{
	return c->film_gb + c->film_gkg * (t_gas - c->film_gtg) + c->film_gka * (t_air - c->film_gta) +
	       c->film_grest * (t - c->film_gt);
}

/* Inside a step (inner: the stages before its end) the quasi-steady film's balance is the
 * linear model, not solved; only the gas's intake (B6) is evaluated, its gas properties to the
 * second order about the step start. The step's end solves the balance, so the embedded error
 * estimate sees what the model misses. */
static void
film_linear(struct bmc_flight_ctx *c, double t, const double *y, const struct site *s,
	    const struct forces *fo, double *f, struct bmc_thermal_q *q, struct bmc_flight_aux *ax)
{
	const struct bmc_wx *wx = &s->wx;
	struct bmc_thermal_air air;
	double rate = film_rate(c, t), tb = film_guess(c, t, y[TG], wx->temperature_k), u;

	/* the gas's conductivity k_s (T/T_s)^e about the step start's T_s, to the second order in
	 * (T - T_s)/T_s (the third, below 1e-8 relative for the < 1% a step moves it, is dropped) */
	u = (y[TG] - c->film_gtg) * c->film_im.inv_t_s;
	air.k_gas = c->film_gk * (1.0 + c->film_ge * u * (1.0 + 0.5 * (c->film_ge - 1.0) * u));
	air.pr_gas = c->film_gpr;
	ax->k_gas = air.k_gas;
	ax->pr_gas = air.pr_gas;
	ax->t_film_b = tb;
	ax->tau_film = c->film_gtau;
	ax->dtb_dtgas = c->film_gkg;
	ax->dtb_dtair = c->film_gka;
	ax->t_film = tb - c->film_gtau * rate;
	if (c->film.model != BMC_THERMAL_THESIS) {
		q->in = bmc_thermal_intake_model_eval(&c->film_im, air.k_gas, fo->geo.effective_area_m2,
						      wx->pressure_pa, s->g, y[TG], ax->t_film);
	} else {
		struct bmc_thermal_geom tg;

		air.t_air_k = wx->temperature_k;
		air.mu_air = bmc_air_viscosity(wx->temperature_k);
		air.g = s->g;
		air.rho_gas = wx->pressure_pa / (c->r_gas * y[TG]);
		tg.a_eff = fo->geo.effective_area_m2;
		q->in = bmc_thermal_gas_intake(&c->film, &air, &tg, y[TG], ax->t_film, 0.0);
	}
	f[TF] = rate;
}

/* The heat flows of (9)-(10) and Appendix B at relative speed `speed`; sets f[TF]. */
static void
heat_flows(struct bmc_flight_ctx *c, double t, const double *y, const struct site *s,
	   const struct forces *fo, double speed, double *f, struct bmc_thermal_q *q,
	   struct bmc_flight_aux *ax)
{
	const struct bmc_mission *m = c->m;
	const struct bmc_wx *wx = &s->wx;
	struct bmc_thermal_rad rad;
	struct bmc_thermal_air air;
	struct bmc_thermal_geom tg;
	double i0, sin_elv, cap;

	if (c->film_qs && c->inner) {
		film_linear(c, t, y, s, fo, f, q, ax);
		return;
	}
	sin_elv = sun_sin_elv(c, t, s->slat, s->clat, y[LON], &i0);
	bmc_thermal_radiation(sin_elv, i0, wx->pressure_pa, y[Z], c->albedo,
			      m->environment.ground_emissivity, c->t_ground_k, &rad);
	air.t_air_k = wx->temperature_k;
	air.p_pa = wx->pressure_pa;
	air.rho_air = wx->density_kgm3;
	air.mu_air = bmc_air_viscosity(wx->temperature_k);
	air.k_air = bmc_air_conductivity(wx->temperature_k);
	air.g = s->g;
	air.speed_ms = speed;
	bmc_thermal_gas_props(c->gas, y[TG], &air.k_gas, &air.pr_gas);
	ax->k_gas = air.k_gas;
	ax->pr_gas = air.pr_gas;
	air.rho_gas = wx->pressure_pa / (c->r_gas * y[TG]);
	tg.r_max = fo->geo.max_radius_m;
	tg.a_top = fo->geo.top_area_m2;
	tg.a_surf = fo->geo.surface_area_m2;
	tg.a_eff = fo->geo.effective_area_m2;
	cap = bmc_thermal_heat_capacity(&c->film, c->m_film, tg.a_surf, c->bub.s_full_m2);
	if (c->film_qs) {
		struct bmc_thermal_qs qs;
		double rate = film_rate(c, t);
		double guess = film_guess(c, t, y[TG], wx->temperature_k);

		ax->t_film = bmc_thermal_film_quasi_steady(&c->film, &rad, &air, &tg, y[TG], guess, cap,
							   rate, q, &qs);
		ax->t_film_b = qs.t_balance;
		ax->tau_film = qs.tau;
		ax->dtb_dtgas = qs.dtb_dtgas;
		ax->dtb_dtair = qs.dtb_dtair;
		q->in = qs.in; /* the gas sees the film at T_film */
		f[TF] = rate;
	} else {
		bmc_thermal_fluxes(&c->film, &rad, &air, &tg, y[TF], y[TG], q);
		f[TF] = q->film_net / cap;
		ax->t_film = y[TF];
		ax->tau_film = q->dnet_dtf < 0 ? cap / -q->dnet_dtf : HUGE_VAL;
	}
}

/* Eq. (11): the drag factor k = 1/2 rho Cd A_top at the state's relative speed (velocity
 * states), else at the speed that balances the net force. (The reduction's first order keeps the
 * constant-Cd rate of change of k.) */
static void
achab_drag(const struct bmc_flight_ctx *c, const struct site *s, const double *y, struct forces *fo)
{
	const struct bmc_wx *wx = &s->wx;
	double q = 0.5 * wx->density_kgm3 * fo->geo.top_area_m2, a, b, cd;

	bmc_drag_achab_terms(c->achab_kcd, c->achab_k1, c->achab_k2, c->achab_a0, wx->density_kgm3,
			     bmc_air_viscosity(wx->temperature_k), s->g, 2.0 * fo->geo.max_radius_m,
			     fo->geo.top_area_m2, &a, &b);
	a *= c->cd_factor;
	b *= c->cd_factor;
	if (c->dyn) {
		double rx = wx->u_ms - y[VX], ry = wx->v_ms - y[VY], rz = wx->w_ms - y[VZ];

		cd = bmc_drag_cd_at(a, b, sqrt(rx * rx + ry * ry + rz * rz));
	} else {
		cd = bmc_drag_balance(a, b, fabs(fo->fnet) / q);
	}
	fo->kd = q * cd;
}

/* The balloon with its gas in each dynamics. */
static void
balloon(struct bmc_flight_ctx *c, double t, const double *y, const struct site *s, double *f,
	struct bmc_flight_aux *ax, struct vel *v)
{
	const struct bmc_wx *wx = &s->wx;
	struct forces fo;
	struct bmc_thermal_q q;
	double speed, dpdt;
	int reduce = 0;

	balloon_forces(c, s, y, &fo, ax);
	if (c->achab)
		achab_drag(c, s, y, &fo);
	if (c->dyn) {
		speed = balloon_full(c, s, &fo, y, f, ax, v);
	} else if (c->mode != BMC_DYN_QUASI_STEADY) {
		speed = balloon_reduced_zeroth(s, &fo, v);
		reduce = 1;
	} else {
		speed = balloon_quasi_steady(s, &fo, v);
	}
	heat_flows(c, t, y, s, &fo, speed, f, &q, ax);
	if (reduce)
		balloon_reduced_first(c, s, &fo, y, q.in, speed, ax, v);
	dpdt = -wx->density_kgm3 * s->g * v->z;
	f[TG] = q.in / (c->cp_gas * fo.meff) + (c->gamma - 1.0) / c->gamma * y[TG] / wx->pressure_pa * dpdt;
	f[MG] = y[MG] > c->m_floor ? -c->valve_rate : 0.0;
}

int
bmc_flight_rhs(struct bmc_flight_ctx *c, double t, const double *y, double *f,
	       struct bmc_flight_aux *ax)
{
	struct site s;
	struct vel v;
	int i;

	c->rhs_evals++;
	for (i = 0; i < NSTATE; i++)
		f[i] = 0.0;
	if (site_at(c, t, y, &s) != 0)
		return -1;
	ax->t_air = s.wx.temperature_k;
	ax->p = s.wx.pressure_pa;
	ax->rho = s.wx.density_kgm3;
	ax->m_eff = y[MG];
	ax->volume = 0.0;
	if (c->descent)
		descent(c, &s, y, f, ax, &v);
	else if (c->kinematic)
		kinematic(c, &s, y, &v);
	else
		balloon(c, t, y, &s, f, ax, &v);
	ax->vz = v.z;
	ax->vx = v.x;
	ax->vy = v.y;
	ax->dta_dt = s.wx.dtemp_dz * v.z;
	f[LAT] = s.klat * v.y;
	f[LON] = s.klon * v.x;
	f[Z] = v.z;
	return 0;
}

int
bmc_flight_dynamics_switch(struct bmc_flight_ctx *c, struct bmc_flight_step *st)
{
	struct bmc_flight_aux *ax = &st->ax;

	if (c->mode != BMC_DYN_ADAPTIVE || c->kinematic)
		return 0;
	if (c->dyn && ax->tau < TAU_DOWN_S &&
	    fabs(st->y[VZ] - ax->vz_qs) < SETTLED * fmax(fabs(ax->vz_qs), 0.1)) {
		c->dyn = 0;
		return 1;
	}
	if (!c->dyn && !c->descent && ax->tau > TAU_UP_S) {
		st->y[VX] = ax->vx;
		st->y[VY] = ax->vy;
		st->y[VZ] = ax->vz;
		c->dyn = 1;
		return 1;
	}
	return 0;
}

/* Keeps T_b at t as the newest anchor (once FILM_RATE_MIN_S after the last). */
static void
film_anchor(struct bmc_flight_ctx *c, double t, double tb)
{
	if (c->film_n > 0 && !(t - c->film_t[2] >= FILM_RATE_MIN_S))
		return;
	c->film_t[0] = c->film_t[1];
	c->film_b[0] = c->film_b[1];
	c->film_t[1] = c->film_t[2];
	c->film_b[1] = c->film_b[2];
	c->film_t[2] = t;
	c->film_b[2] = tb;
	if (c->film_n < 3)
		c->film_n++;
	film_rate_fit(c);
}

/* The next step's first guess of T_b, from the state st->y at st->t and its evaluation ax. */
static void
film_guess_from(struct bmc_flight_ctx *c, const struct bmc_flight_step *st,
		const struct bmc_flight_aux *ax)
{
	c->film_gb = ax->t_film_b;
	c->film_gt = st->t;
	c->film_gtg = st->y[TG];
	c->film_gta = ax->t_air;
	c->film_gkg = ax->dtb_dtgas;
	c->film_gka = ax->dtb_dtair;
	c->film_gtau = ax->tau_film;
	c->film_gk = ax->k_gas; /* ax evaluated the heat flows at st->y */
	c->film_gpr = ax->pr_gas;
	bmc_thermal_intake_model_init(&c->film, c->r_gas, st->y[TG], c->film_gpr, &c->film_im);
	c->film_grest = film_rate(c, st->t) - ax->dtb_dtgas * st->f[TG] - ax->dtb_dtair * ax->dta_dt;
}

int
bmc_flight_film_switch(struct bmc_flight_ctx *c, struct bmc_flight_step *st)
{
	struct bmc_flight_aux ax;
	double f[NSTATE], tfc;
	int rc;

	if (c->mode == BMC_DYN_FULL || c->kinematic || c->descent)
		return 0;
	if (c->film_qs) {
		if (!(st->ax.tau_film > TAU_FILM_UP_S))
			return 0;
		c->film_qs = 0;
		c->film_cand = 0;
		return 1;
	}
	if (!(st->ax.tau_film < TAU_FILM_DOWN_S)) {
		c->film_cand = 0;
		return 0;
	}
	/* A candidate: T_b at every step end from here on gives its rate; the film leaves the state
	 * once the state is within FILM_SETTLED_K of the quasi-steady film at that rate (after the
	 * launch the film starts at the air's temperature and takes a few time constants). */
	if (!c->film_cand) {
		c->film_cand = 1;
		c->film_n = 0;
	}
	c->film_qs = 1;
	c->film_rate0 = st->f[TF];
	film_rate_fit(c);
	/* the first guess: the state at its own rate */
	c->film_gb = st->y[TF] + st->ax.tau_film * st->f[TF];
	c->film_gt = st->t;
	c->film_gkg = c->film_gka = c->film_grest = 0.0;
	rc = bmc_flight_rhs(c, st->t, st->y, f, &ax);
	c->film_qs = 0;
	if (rc != 0) {
		c->fail = 0;
		return 0;
	}
	film_anchor(c, st->t, ax.t_film_b);
	if (c->film_n < 2)
		return 0;
	tfc = ax.t_film_b - ax.tau_film * film_rate(c, st->t);
	if (!(fabs(tfc - st->y[TF]) < FILM_SETTLED_K))
		return 0;
	c->film_qs = 1;
	c->film_cand = 0;
	st->y[TF] = tfc;
	film_guess_from(c, st, &ax);
	return 1;
}

void
bmc_flight_film_advance(struct bmc_flight_ctx *c, struct bmc_flight_step *st)
{
	const struct bmc_flight_aux *ax = &st->ax;

	if (!c->film_qs || c->descent || c->kinematic)
		return;
	st->y[TF] = ax->t_film;
	film_anchor(c, st->t, ax->t_film_b);
	film_guess_from(c, st, ax);
}
