/* The events of a flight (enum bmc_flight_event): located inside a step on the dense output, then
 * acted on at the step's end: the landing, the start of the descent (termination by altitude or
 * time, the kinematic burst), the kinematic float, and the [control] ballast drops and valve
 * openings. */
#include "config.h"

#include <math.h>

#include "flight/flight.h"
#include "flight/flight_int.h"
#include "mission/mission.h"
#include "weather/weather.h"

const char *
bmc_flight_event_name(int ev)
{
	switch (ev) {
	case BMC_FEV_NONE: return "none";
	case BMC_FEV_LANDING: return "landing";
	case BMC_FEV_TERMINATION_ALTITUDE: return "termination at altitude";
	case BMC_FEV_TERMINATION_TIME: return "termination at time";
	case BMC_FEV_CONTROL: return "control event";
	case BMC_FEV_FLOAT_REACHED: return "float reached";
	case BMC_FEV_BURST: return "burst";
	case BMC_FEV_LEFT_DATA: return "left the weather data";
	case BMC_FEV_FILM_OVERHEAT: return "film overheated";
	}
	return "unknown";
}

double
bmc_flight_event_next_time(const struct bmc_flight_ctx *c, double t, double t_max)
{
	const struct bmc_mission *m = c->m;
	double tstop = t_max;
	int i;

	if (!c->descent && c->t_term < tstop)
		tstop = c->t_term;
	if (!c->descent && c->t_pause < tstop)
		tstop = c->t_pause;
	for (i = 0; i < m->control.nevents; i++) {
		const struct bmc_event *e = &m->control.events[i];

		if (!c->ev_done[i] && !e->by_altitude && e->time_s > t && e->time_s < tstop)
			tstop = e->time_s;
		if (c->valve_open[i] && c->valve_end[i] > t && c->valve_end[i] < tstop)
			tstop = c->valve_end[i];
	}
	return tstop;
}

/* Ground height under (lat, lon): the launch elevation unless the weather has orography. */
static double
ground_at(const struct bmc_flight_ctx *c, double lat, double lon)
{
	double gm, lf;

	if (bmc_weather_ground(c->w, lat, lon, &gm, &lf) == 0)
		return gm;
	return c->m->launch.elevation_m;
}

/* Keeps the event at th if it comes before the one found so far. */
static void
consider(struct bmc_flight_hit *hit, int kind, int idx, double th)
{
	if (th < hit->th) {
		hit->th = th;
		hit->kind = kind;
		hit->idx = idx;
	}
}

void
bmc_flight_event_find(struct bmc_flight_ctx *c, const struct bmc_flight_step *st, double h,
		      struct bmc_flight_hit *hit)
{
	const struct bmc_mission *m = c->m;
	const double *y = st->y, *y1 = st->y1;
	double level, gl;
	int i;

	hit->kind = BMC_FEV_NONE;
	hit->idx = -1;
	hit->th = 2.0;
	/* the ground under the step's end (only where it could be reached: the landing tests below
	 * and in the event's action compare heights under ground_max alone) */
	if (c->orography && !(y1[Z] > c->ground_max))
		c->ground = ground_at(c, y1[LAT], y1[LON]);
	/* Before termination a balloon lands only below both the launch site and the ground (a
	 * coarse model ground may lie above the real launch site). */
	gl = c->descent || c->ground < m->launch.elevation_m ? c->ground : m->launch.elevation_m;
	hit->gl = gl;
	if (y1[Z] < gl && (c->descent || (st->t > 0 && st->f1[Z] < 0)))
		consider(hit, BMC_FEV_LANDING, -1, bmc_flight_cross_z(st, h, gl));
	if (c->descent)
		return;
	if (c->term_alt && y[Z] < m->flight.termination_altitude_m &&
	    y1[Z] >= m->flight.termination_altitude_m)
		consider(hit, BMC_FEV_TERMINATION_ALTITUDE, -1,
			 bmc_flight_cross_z(st, h, m->flight.termination_altitude_m));
	for (i = 0; i < m->control.nevents; i++) {
		const struct bmc_event *e = &m->control.events[i];

		level = e->altitude_m;
		if (c->ev_done[i] || !e->by_altitude)
			continue;
		if ((y[Z] < level) != (y1[Z] < level))
			consider(hit, BMC_FEV_CONTROL, i, bmc_flight_cross_z(st, h, level));
	}
	/* The quasi-steady film is not integrated, but the step's ends carry its values and its rate
	 * (bmc_flight_dp_step), so its dense output finds the crossing as the state's does. */
	if (!c->kinematic && c->t_film_max > 0 && y[TF] < c->t_film_max && y1[TF] >= c->t_film_max)
		consider(hit, BMC_FEV_FILM_OVERHEAT, -1, bmc_flight_cross(st, h, TF, c->t_film_max));
	if (c->kinematic && !c->floating_kin) {
		int is_float = m->balloon.float_altitude_m > 0;

		level = is_float ? m->balloon.float_altitude_m : m->balloon.burst_altitude_m;
		if (level > 0 && y1[Z] >= level)
			consider(hit, is_float ? BMC_FEV_FLOAT_REACHED : BMC_FEV_BURST, -1,
				 bmc_flight_cross_z(st, h, level));
	}
}

/* The envelope is cut away (or bursts): the payload descends under its parachute. */
static void
start_descent(struct bmc_flight_ctx *c, struct bmc_flight_step *st, int why,
	      struct bmc_flight_result *res)
{
	res->termination_time_s = st->t;
	res->termination_lat = st->y[LAT];
	res->termination_lon = st->y[LON];
	res->termination_alt_m = st->y[Z];
	res->descent_event = why;
	c->descent = 1;
	c->cda_descent = bmc_descent_drag_area(c->m, c->m_payload);
	if (c->dyn) {
		st->y[VZ] = st->f[Z];
	} else if (c->mode == BMC_DYN_ADAPTIVE) {
		/* the payload starts from the balloon's velocity: the first seconds of the fall
		 * need the velocity states */
		st->y[VX] = st->ax.vx;
		st->y[VY] = st->ax.vy;
		st->y[VZ] = st->ax.vz;
		c->dyn = 1;
	}
}

/* Ballast drops and valve openings due at st->t; nonzero when one changed the flight. */
static int
control_act(struct bmc_flight_ctx *c, const struct bmc_flight_step *st,
	    const struct bmc_flight_hit *hit, const struct bmc_member *mem,
	    struct bmc_flight_result *res)
{
	const struct bmc_mission *m = c->m;
	double t = st->t;
	int i, changed = 0;

	/* the gas is nearly gone: the open valves close; what they did not let out is not counted */
	if (c->valve_rate > 0 && st->y[MG] <= c->m_floor) {
		for (i = 0; i < m->control.nevents; i++) {
			const struct bmc_event *e = &m->control.events[i];

			if (!c->valve_open[i])
				continue;
			res->gas_valved_kg -= e->rate_kgs * mem->valve_factor * fmax(c->valve_end[i] - t, 0.0);
			c->valve_open[i] = 0;
		}
		c->valve_rate = 0;
		changed = 1;
	}
	for (i = 0; i < m->control.nevents; i++) {
		const struct bmc_event *e = &m->control.events[i];
		int fire = !c->ev_done[i] &&
			   ((e->by_altitude && hit->kind == BMC_FEV_CONTROL && hit->idx == i) ||
			    (!e->by_altitude && t >= e->time_s - 1e-9));

		if (c->valve_open[i] && t >= c->valve_end[i] - 1e-9) {
			c->valve_open[i] = 0;
			c->valve_rate -= e->rate_kgs * mem->valve_factor;
			if (c->valve_rate < 0)
				c->valve_rate = 0;
			changed = 1;
		}
		if (!fire)
			continue;
		c->ev_done[i] = 1;
		changed = 1;
		if (e->kind == BMC_EVENT_BALLAST) {
			double dm = e->mass_kg * mem->ballast_factor;

			if (dm > c->m_payload - 1e-3)
				dm = c->m_payload - 1e-3;
			if (dm > 0) {
				c->m_payload -= dm;
				res->ballast_dropped_kg += dm;
			}
		} else if (e->duration_s > 0 && e->rate_kgs > 0) {
			c->valve_open[i] = 1;
			c->valve_end[i] = t + e->duration_s;
			c->valve_rate += e->rate_kgs * mem->valve_factor;
			res->gas_valved_kg += e->rate_kgs * mem->valve_factor * e->duration_s;
		}
	}
	return changed;
}

int
bmc_flight_event_act(struct bmc_flight_ctx *c, struct bmc_flight_step *st,
		     const struct bmc_flight_hit *hit, const struct bmc_member *mem,
		     struct bmc_flight_result *res)
{
	double *y = st->y;
	int k = hit->kind;

	if (k == BMC_FEV_LANDING || (y[Z] <= hit->gl && c->descent)) {
		res->end = BMC_END_LANDED;
		res->final_event = BMC_FEV_LANDING;
		res->landing_lat = y[LAT];
		res->landing_lon = y[LON];
		res->landing_time_s = st->t;
		res->ground_m = hit->gl;
		if (isnan(res->termination_time_s)) {
			res->termination_time_s = st->t;
			res->termination_lat = y[LAT];
			res->termination_lon = y[LON];
			res->termination_alt_m = y[Z];
			res->descent_event = BMC_FEV_LANDING;
		}
		y[Z] = hit->gl;
		return BMC_FNEXT_LANDED;
	}
	if (c->descent)
		return BMC_FNEXT_ON;
	if (k == BMC_FEV_TERMINATION_ALTITUDE || k == BMC_FEV_FLOAT_REACHED || k == BMC_FEV_BURST ||
	    k == BMC_FEV_FILM_OVERHEAT || st->t >= c->t_term - 1e-9) {
		if (k == BMC_FEV_FLOAT_REACHED) {
			c->floating_kin = 1;
			y[Z] = c->m->balloon.float_altitude_m;
		} else {
			start_descent(c, st, k == BMC_FEV_TERMINATION_ALTITUDE || k == BMC_FEV_BURST ||
					     k == BMC_FEV_FILM_OVERHEAT ? k : BMC_FEV_TERMINATION_TIME, res);
		}
		bmc_flight_error_scales(c, st);
		bmc_flight_rhs(c, st->t, st->y, st->f, &st->ax);
		st->h = 1.0;
		return BMC_FNEXT_RESTART;
	}
	if (control_act(c, st, hit, mem, res)) {
		bmc_flight_rhs(c, st->t, st->y, st->f, &st->ax);
		st->h = st->h < 5.0 ? st->h : 5.0;
	}
	return BMC_FNEXT_ON;
}
