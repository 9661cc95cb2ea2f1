/* A flight started from an observed state (bmc_flight_setup.start) instead of the launch site.
 *
 * The observation gives the place and time (and perhaps the vertical speed); the rest of the state
 * follows from the member: its gas is what its free lift put in at launch, less what the valve
 * events before the state let out and, where the member's envelope is full, what vented
 * (M = P V_max / (R T_g)); its gas and film temperatures are their balance at that place and time,
 * found by relaxing the heat equations (Appendix B) with the place held fixed: explicit steps of
 * RELAX_DT_S (below the film's ~20 s time constant) until both rates are below RELAX_TOL_KS. With
 * the vertical speed observed, the gas's adiabatic term uses it; otherwise the balloon's
 * quasi-steady speed at that state. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "base/cause.h"
#include "base/geo.h"
#include "flight/flight.h"
#include "flight/flight_int.h"
#include "mission/mission.h"
#include "physics/envelope.h"
#include "weather/weather.h"

#define RELAX_DT_S 4.0
#define RELAX_MAX 2000         /* 8000 s of relaxation at most */
#define RELAX_TOL_KS 1e-5      /* K/s */

/* The control events before the start: ballast dropped and valve gas let out (events by altitude
 * count when the start is above their altitude). Returns the gas mass the valves took. */
static double
events_before(struct bmc_flight_ctx *c, const struct bmc_member *mem, double t, double z,
	      struct bmc_flight_result *res)
{
	const struct bmc_mission *m = c->m;
	double valved = 0.0;
	int i;

	for (i = 0; i < m->control.nevents; i++) {
		const struct bmc_event *e = &m->control.events[i];

		if (e->by_altitude ? !(z > e->altitude_m) : !(e->time_s < t))
			continue;
		c->ev_done[i] = 1;
		if (e->kind == BMC_EVENT_BALLAST) {
			double dm = e->mass_kg * mem->ballast_factor;

			if (dm > c->m_payload - 1e-3)
				dm = c->m_payload - 1e-3;
			if (dm > 0) {
				c->m_payload -= dm;
				res->ballast_dropped_kg += dm;
			}
		} else if (e->duration_s > 0 && e->rate_kgs > 0) {
			double open = e->by_altitude ? e->duration_s : fmin(e->duration_s, t - e->time_s);

			valved += e->rate_kgs * mem->valve_factor * open;
			if (!e->by_altitude && e->time_s + e->duration_s > t) {
				c->valve_open[i] = 1;
				c->valve_end[i] = e->time_s + e->duration_s;
				c->valve_rate += e->rate_kgs * mem->valve_factor;
			}
		}
	}
	res->gas_valved_kg += valved;
	return valved;
}

static int
outside(struct bmc_flight_ctx *c, double lat, double lon, double z, double t,
	struct bmc_flight_result *res, char **cause)
{
	bmc_weather_explain(c->w, lat, lon, z, c->t0 + t, cause);
	res->end = BMC_END_LEFT_DATA;
	res->final_event = BMC_FEV_LEFT_DATA;
	return BMC_EFAIL;
}

int
bmc_flight_start_state(struct bmc_flight_ctx *c, const struct bmc_flight_setup *s,
		       const struct bmc_member *mem, struct bmc_flight_step *st,
		       struct bmc_flight_result *res, char **cause)
{
	const struct bmc_flight_start *o = s->start;
	const struct bmc_mission *m = c->m;
	struct bmc_wx wx, w0;
	double *y = st->y, t = o->time - c->t0, lat, lon, z, m0;
	int dyn = c->dyn, i;

	if (t < 0) {
		bmc_cause_set(cause, "the start state's time is %.0f s before the launch; a start "
			      "state must be at or after launch.time.", -t);
		res->end = BMC_END_NUMERIC;
		return BMC_EINPUT;
	}
	bmc_geo_from_enu(o->lat, o->lon, mem->start_east_m, mem->start_north_m, &lat, &lon);
	z = o->alt_m + mem->start_dz_m;
	if (z < m->launch.elevation_m)
		z = m->launch.elevation_m;
	if (bmc_weather_sample(c->w, c->pert, &c->cur, lat, lon, z, o->time, &wx) != 0)
		return outside(c, lat, lon, z, t, res, cause);
	/* the air at the launch site: the ground's IR temperature and the launch's references */
	if (bmc_weather_sample(c->w, c->pert, &c->cur, m->launch.latitude, m->launch.longitude,
			       m->launch.elevation_m, c->t0, &w0) != 0)
		w0 = wx;
	c->t_ground_k = m->environment.ground_temperature_k > 0 ? m->environment.ground_temperature_k
								: w0.temperature_k;
	c->t_ground_k += mem->ground_temperature_shift_k;
	c->albedo = fmin(fmax(mem->albedo, 0.0), 1.0);
	st->t = t;
	memset(y, 0, NSTATE * sizeof *y);
	y[LAT] = lat;
	y[LON] = lon;
	y[Z] = z;
	y[TG] = y[TF] = wx.temperature_k;
	y[VX] = wx.u_ms + c->bias_e;
	y[VY] = wx.v_ms + c->bias_n;
	y[VZ] = o->have_vz ? o->vz_ms : 0.0;
	m0 = c->kinematic ? 0.0
			  : bmc_envelope_gas_mass(s->envelope->gross_mass_kg, mem->free_lift, c->r_gas);
	if (!c->kinematic)
		bmc_flight_launch_refs(c, m0, &w0);
	m0 -= events_before(c, mem, t, z, res);
	st->m0 = m0 > 0 ? m0 : 0.0;
	y[MG] = st->m0;

	if (c->kinematic) {
		if (m->balloon.float_altitude_m > 0 && z >= m->balloon.float_altitude_m - 1.0) {
			c->floating_kin = 1;
			y[Z] = m->balloon.float_altitude_m;
		}
	} else {
		/* the heat balance at the place; without an observed vz the quasi-steady one */
		c->dyn = o->have_vz && (c->mode == BMC_DYN_FULL || c->mode == BMC_DYN_ADAPTIVE);
		for (i = 0; i < RELAX_MAX; i++) {
			if (bmc_flight_rhs(c, t, y, st->f, &st->ax))
				return outside(c, lat, lon, z, t, res, cause);
			if (st->ax.m_eff < y[MG])
				y[MG] = st->ax.m_eff;
			y[TG] += RELAX_DT_S * st->f[TG];
			y[TF] += RELAX_DT_S * st->f[TF];
			if (fabs(st->f[TG]) < RELAX_TOL_KS && fabs(st->f[TF]) < RELAX_TOL_KS)
				break;
		}
		if (bmc_flight_rhs(c, t, y, st->f, &st->ax))
			return outside(c, lat, lon, z, t, res, cause);
		if (st->ax.m_eff < y[MG])
			y[MG] = st->ax.m_eff;
		if (!o->have_vz)
			y[VZ] = st->ax.vz;
		c->dyn = dyn;
	}
	c->rhs_evals = 0;
	c->ground = m->launch.elevation_m;
	if (bmc_flight_rhs(c, t, y, st->f, &st->ax))
		return outside(c, lat, lon, z, t, res, cause);
	st->h = c->dyn ? 0.5 : 2.0;
	st->lerrold = log(1e-4);
	bmc_flight_error_scales(c, st);
	return BMC_OK;
}
