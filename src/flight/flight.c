/* One flight from launch to landing: the setup of its context and launch state, the loop of
 * accepted steps (integrator.c) with the events acted on between them (events.c), the track and
 * the float time. The equations are in dynamics.c. */
#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/cause.h"
#include "base/constants.h"
#include "flight/flight.h"
#include "flight/flight_int.h"
#include "mission/mission.h"
#include "physics/envelope.h"
#include "physics/gas.h"
#include "physics/thermal.h"
#include "weather/atmosphere.h"
#include "weather/weather.h"

#define HIST_CAP 32768          /* step history for the float time (per workspace) */
#define TRACK_DT 10.0           /* s between track points */
#define DEFAULT_RTOL 1e-6
#define DEFAULT_MAX_DURATION (48.0 * 3600.0)
#define VALVE_FLOOR 0.02        /* a valve cannot empty the balloon: it closes at 2% of the launch gas */

struct bmc_flight_ws {
	double hist_t[HIST_CAP], hist_z[HIST_CAP], hist_v[HIST_CAP]; /* step ends: t, z, dz/dt */
	int nhist;
};

void
bmc_flight_setup_init(struct bmc_flight_setup *s, const struct bmc_mission *m,
		      const struct bmc_envelope *env, const bmc_weather *w)
{
	memset(s, 0, sizeof *s);
	s->mission = m;
	s->envelope = env;
	s->weather = w;
	s->rtol_scale = 1.0;
	s->full_dynamics = m->flight.dynamics;
}

void
bmc_member_nominal(const struct bmc_mission *m, struct bmc_member *mem)
{
	mem->free_lift = m->balloon.free_lift;
	mem->drag_coefficient = m->balloon.drag_coefficient;
	mem->volume_factor = 1.0;
	mem->ballast_factor = 1.0;
	mem->valve_factor = 1.0;
	mem->film_absorptivity = m->film.absorptivity;
	mem->film_emissivity = m->film.emissivity;
	mem->albedo = m->environment.albedo;
	mem->ground_temperature_shift_k = 0.0;
	mem->wind_bias_east_ms = mem->wind_bias_north_ms = 0.0;
	mem->start_east_m = mem->start_north_m = mem->start_dz_m = 0.0;
}

bmc_flight_ws *
bmc_flight_ws_alloc(void)
{
	return calloc(1, sizeof(struct bmc_flight_ws));
}

void
bmc_flight_ws_free(bmc_flight_ws *ws)
{
	free(ws);
}

const char *
bmc_flight_end_name(int end)
{
	switch (end) {
	case BMC_END_LANDED: return "landed";
	case BMC_END_LEFT_DATA: return "left the weather data";
	case BMC_END_NO_LIFT: return "no lift";
	case BMC_END_TIMEOUT: return "still aloft at the maximum duration";
	case BMC_END_NUMERIC: return "integration failed";
	case BMC_END_CANCELLED: return "cancelled";
	}
	return "unknown";
}

const char *
bmc_phase_name(int phase)
{
	switch (phase) {
	case BMC_PHASE_ASCENT: return "ascent";
	case BMC_PHASE_FLOAT: return "float";
	case BMC_PHASE_DESCENT: return "descent";
	case BMC_PHASE_LANDED: return "landed";
	}
	return "unknown";
}

/* Records the flight at (t, y) as the track's next point. */
static int
track_push(struct bmc_flight_ctx *c, bmc_track *tr, double t, const double *y)
{
	struct bmc_track_point *p;
	double f[NSTATE];
	struct bmc_flight_aux ax;

	if ((p = bmc_track_append(tr)) == NULL)
		return -1;
	memset(&ax, 0, sizeof ax);
	if (bmc_flight_rhs(c, t, y, f, &ax)) {
		c->fail = 0; /* a track point outside the data is not the flight's failure */
		ax.vz = f[Z];
	}
	c->rhs_evals--;
	p->t_s = t;
	p->lat = y[LAT];
	p->lon = y[LON];
	p->alt_m = y[Z];
	p->vz_ms = ax.vz;
	p->gas_temp_k = c->kinematic || c->descent ? ax.t_air : y[TG];
	p->film_temp_k = c->kinematic || c->descent ? ax.t_air : ax.t_film;
	p->air_temp_k = ax.t_air;
	p->volume_m3 = ax.volume;
	p->gas_mass_kg = c->descent ? 0.0 : ax.m_eff;
	p->phase = c->descent ? BMC_PHASE_DESCENT : BMC_PHASE_ASCENT;
	return 0;
}

static int
track_oom(char **cause)
{
	bmc_cause_set(cause, "out of memory for the flight's track.");
	return BMC_ENOMEM;
}

/* The physical model's part of the context: the film, the envelope's geometry (the ascent shapes
 * or the bubble relations) and the drag model. */
static int
balloon_init(struct bmc_flight_ctx *c, const struct bmc_flight_setup *s, const struct bmc_member *mem,
	     struct bmc_flight_result *res, char **cause)
{
	const struct bmc_mission *m = s->mission;
	struct bmc_thermal_film base;
	int rc;

	if (s->envelope == NULL || !(s->envelope->volume_m3 > 0)) {
		bmc_cause_set(cause, "the physical model needs a designed envelope.");
		res->end = BMC_END_NUMERIC;
		return BMC_EINPUT;
	}
	if ((rc = bmc_thermal_film_init(m, &base, cause)) != BMC_OK) {
		res->end = BMC_END_NUMERIC;
		return rc;
	}
	/* the member's thermal draws (the nominal member gives base back) */
	bmc_thermal_film_vary(&base, mem->film_absorptivity, mem->film_emissivity, &c->film);
	c->vmax = s->envelope->volume_m3 * mem->volume_factor;
	c->cd = mem->drag_coefficient;
	c->cvm = m->balloon.virtual_mass_coefficient;
	c->m_film = s->envelope->envelope_mass_kg;
	if (m->flight.geometry == BMC_GEOMETRY_SHAPES) {
		if (s->envelope->shapes_n < 2) {
			bmc_cause_set(cause, "flight.geometry = shapes: the partly inflated shapes of this "
				      "envelope (Sigma = %.4g) could not be solved; use flight.geometry = "
				      "bubble.", s->envelope->sigma);
			res->end = BMC_END_NUMERIC;
			return BMC_EINPUT;
		}
		bmc_envelope_shapes_init(s->envelope, mem->volume_factor, &c->bub);
	} else {
		bmc_envelope_bubble_init(s->envelope, mem->volume_factor, &c->bub);
	}
	c->achab = m->balloon.drag_model == BMC_DRAG_ACHAB;
	c->cd_factor = mem->drag_coefficient / m->balloon.drag_coefficient;
	c->achab_kcd = m->balloon.drag_kcd;
	c->achab_k1 = m->balloon.drag_k1;
	c->achab_k2 = m->balloon.drag_k2;
	return BMC_OK;
}

/* The context of one flight: the gas, the model's inputs, the termination and the events. */
static int
ctx_init(struct bmc_flight_ctx *c, const struct bmc_flight_setup *s, const struct bmc_member *mem,
	 const bmc_wind_pert *pert, double t_max, struct bmc_flight_result *res, char **cause)
{
	const struct bmc_mission *m = s->mission;
	struct bmc_wx_extent ext;
	int rc;

	memset(c, 0, sizeof *c);
	c->m = m;
	c->w = s->weather;
	c->pert = pert;
	c->t0 = m->launch.time;
	c->kinematic = m->balloon.model == BMC_MODEL_KINEMATIC;
	c->mode = c->kinematic ? BMC_DYN_QUASI_STEADY : s->full_dynamics;
	if (c->mode != BMC_DYN_FULL && c->mode != BMC_DYN_QUASI_STEADY)
		c->mode = BMC_DYN_ADAPTIVE;
	c->dyn = c->mode == BMC_DYN_FULL || c->mode == BMC_DYN_ADAPTIVE; /* the launch from rest */
	c->sun_k = -1e300;
	c->gas = m->balloon.gas;
	c->r_gas = bmc_gas_props(c->gas)->r;
	c->cp_gas = bmc_gas_props(c->gas)->cp;
	c->gamma = bmc_gas_props(c->gas)->gamma;
	c->film_ge = bmc_gas_props(c->gas)->k_exponent;
	if (c->kinematic) {
		if ((rc = bmc_kinematic_check(m, cause)) != BMC_OK) {
			res->end = BMC_END_NO_LIFT;
			return rc;
		}
	} else if ((rc = balloon_init(c, s, mem, res, cause)) != BMC_OK) {
		return rc;
	}
	c->m_payload = m->balloon.payload_mass_kg;
	c->t_pause = HUGE_VAL;
	c->bias_e = mem->wind_bias_east_ms;
	c->bias_n = mem->wind_bias_north_ms;
	c->cda_descent = bmc_descent_drag_area(m, c->m_payload);
	bmc_weather_extent(c->w, &ext);
	c->orography = ext.gridded && ext.has_orography;
	c->ground = m->launch.elevation_m;
	c->ground_max = fmax(ext.ground_max_m, m->launch.elevation_m) + 1.0;

	c->term_alt = m->flight.termination == BMC_TERM_ALTITUDE;
	c->t_film_max = m->film.max_temperature_k;
	if (m->flight.termination == BMC_TERM_TIME)
		c->t_term = m->flight.termination_time - c->t0;
	else if (m->flight.termination == BMC_TERM_DURATION)
		c->t_term = m->flight.termination_duration_s > 0 ? m->flight.termination_duration_s : 5 * 3600.0;
	else
		c->t_term = HUGE_VAL;
	if (c->kinematic && m->balloon.float_altitude_m <= 0 && m->balloon.burst_altitude_m <= 0 &&
	    !(c->t_term < HUGE_VAL) && !c->term_alt)
		c->t_term = t_max;
	return BMC_OK;
}

void
bmc_flight_launch_refs(struct bmc_flight_ctx *c, double m0, const struct bmc_wx *wx)
{
	const struct bmc_mission *m = c->m;

	c->m_floor = VALVE_FLOOR * m0;
	if (c->achab) {
		/* eq. (11)'s reference: the drag area at launch; k2 calibrated when no constant is given */
		struct bmc_envelope_geometry g;
		double v0 = fmin(m0 * c->r_gas * wx->temperature_k / wx->pressure_pa, c->vmax);
		double z = m->launch.elevation_m;

		bmc_flight_geometry(c, v0, &g);
		c->achab_a0 = g.top_area_m2;
		if (c->achab_k1 == 0.0 && c->achab_k2 == 0.0)
			c->achab_k2 = bmc_drag_achab_calibrate_k2(m->balloon.drag_coefficient, c->achab_kcd,
								  g.top_area_m2, wx->density_kgm3,
								  bmc_air_viscosity(wx->temperature_k),
								  BMC_G0 * pow(BMC_R0_EARTH / (BMC_R0_EARTH + z), 2.0),
								  2.0 * g.max_radius_m);
	}
}

/* The launch state (the gas and the film at the air temperature, at rest in the horizontal
 * wind), its lift, the first track point and the first step. */
static int
launch(struct bmc_flight_ctx *c, const struct bmc_flight_setup *s, const struct bmc_member *mem,
       struct bmc_flight_step *st, struct bmc_flight_result *res, bmc_track *track, char **cause)
{
	const struct bmc_mission *m = c->m;
	struct bmc_wx wx;
	double *y = st->y;

	if (bmc_weather_sample(c->w, c->pert, &c->cur, m->launch.latitude, m->launch.longitude,
			       m->launch.elevation_m, c->t0, &wx) != 0) {
		bmc_weather_explain(c->w, m->launch.latitude, m->launch.longitude, m->launch.elevation_m,
				    c->t0, cause);
		res->end = BMC_END_LEFT_DATA;
		res->final_event = BMC_FEV_LEFT_DATA;
		return BMC_EFAIL;
	}
	c->t_ground_k = m->environment.ground_temperature_k > 0 ? m->environment.ground_temperature_k
								: wx.temperature_k;
	c->t_ground_k += mem->ground_temperature_shift_k;
	c->albedo = fmin(fmax(mem->albedo, 0.0), 1.0);
	y[LAT] = m->launch.latitude;
	y[LON] = m->launch.longitude;
	y[Z] = m->launch.elevation_m;
	y[TG] = y[TF] = wx.temperature_k;
	st->m0 = c->kinematic ? 0.0
			      : bmc_envelope_gas_mass(s->envelope->gross_mass_kg, mem->free_lift, c->r_gas);
	y[MG] = st->m0;
	bmc_flight_launch_refs(c, st->m0, &wx);
	y[VX] = wx.u_ms + c->bias_e;
	y[VY] = wx.v_ms + c->bias_n;
	y[VZ] = 0.0;

	if (bmc_flight_rhs(c, 0, y, st->f, &st->ax)) {
		bmc_weather_explain(c->w, y[LAT], y[LON], y[Z], c->t0, cause);
		res->end = BMC_END_LEFT_DATA;
		res->final_event = BMC_FEV_LEFT_DATA;
		return BMC_EFAIL;
	}
	if (!c->kinematic && !(st->ax.vz > wx.w_ms) && !(c->dyn && st->f[VZ] > 0)) {
		bmc_cause_set(cause, "the balloon has no lift at launch: %.3g kg of gas (free lift %.3g) in "
			      "%.4g m^3 does not carry the %.4g kg it must lift.", y[MG], mem->free_lift,
			      st->ax.volume, c->m_film + c->m_payload + y[MG]);
		res->end = BMC_END_NO_LIFT;
		return BMC_EFAIL;
	}
	if (track != NULL && track_push(c, track, 0, y) != 0)
		return track_oom(cause);
	st->h = c->dyn ? 0.5 : 2.0;
	st->lerrold = log(1e-4);
	bmc_flight_error_scales(c, st);
	return BMC_OK;
}

/* After an accepted step: the track points inside it, the maximum altitude, the advance, the
 * ascent's history and the instant venting. */
static int
step_record(struct bmc_flight_ctx *c, struct bmc_flight_step *st, bmc_flight_ws *ws,
	    struct bmc_flight_result *res, bmc_track *track, double *next_track, double *zmax,
	    double *tmax_alt, char **cause)
{
	double ye[NSTATE], h = st->h;

	if (track != NULL) {
		while (*next_track <= st->t + h) {
			bmc_flight_dense(st, h, (*next_track - st->t) / h, ye);
			if (track_push(c, track, *next_track, ye) != 0)
				return track_oom(cause);
			*next_track += TRACK_DT;
		}
	}
	/* Maximum altitude: the step's ends, or inside it where vz changes sign. */
	if (!c->descent) {
		if (st->f[Z] > 0 && st->f1[Z] <= 0) {
			double th = bmc_flight_peak_th(st, h), zm = bmc_flight_dense_z(st, h, th);

			if (zm > *zmax) {
				*zmax = zm;
				*tmax_alt = st->t + th * h;
			}
		}
		if (st->y1[Z] > *zmax) {
			*zmax = st->y1[Z];
			*tmax_alt = st->t + h;
		}
	}
	st->t += h;
	memcpy(st->y, st->y1, sizeof st->y);
	memcpy(st->f, st->f1, sizeof st->f);
	res->steps++;
	if (!c->descent && ws->nhist < HIST_CAP) {
		ws->hist_t[ws->nhist] = st->t;
		ws->hist_z[ws->nhist] = st->y[Z];
		ws->hist_v[ws->nhist] = st->f[Z];
		ws->nhist++;
	}
	/* Instant venting: the gas beyond V_max has left. */
	if (!c->descent && !c->kinematic && st->ax.m_eff < st->y[MG]) {
		res->gas_vented_kg += st->y[MG] - st->ax.m_eff;
		st->y[MG] = st->ax.m_eff;
	}
	if (st->y[MG] < 0)
		st->y[MG] = 0;
	bmc_flight_film_advance(c, st);
	st->h = st->hnew;
	return BMC_OK;
}

/* Where the altitude's cubic Hermite between (za, va) and (zb, vb) over h first reaches level
 * (za < level <= zb): bisection to BMC_FLIGHT_EVENT_TOL_S. */
static double
hermite_cross(double za, double va, double zb, double vb, double h, double level)
{
	double a = 0.0, b = 1.0;
	int i;

	for (i = 0; i < 60 && (b - a) * h > BMC_FLIGHT_EVENT_TOL_S; i++) {
		double th = 0.5 * (a + b), t2 = th * th, t3 = t2 * th;
		double z = (2 * t3 - 3 * t2 + 1) * za + (t3 - 2 * t2 + th) * h * va +
			   (-2 * t3 + 3 * t2) * zb + (t3 - t2) * h * vb;

		if (z < level)
			a = th;
		else
			b = th;
	}
	return b;
}

/* The float time: the first time the altitude reaches 99% of its maximum (on the steps' dense
 * output, from the ascent's step history), else the time of the maximum. */
static double
float_time(const bmc_flight_ws *ws, double t_start, double z_launch, double v_start, double zmax,
	   double tmax_alt)
{
	double level = 0.99 * zmax;
	int i;

	for (i = 0; i < ws->nhist; i++) {
		if (ws->hist_z[i] >= level) {
			double ta = i > 0 ? ws->hist_t[i - 1] : t_start;
			double za = i > 0 ? ws->hist_z[i - 1] : z_launch;
			double va = i > 0 ? ws->hist_v[i - 1] : v_start;
			double tb = ws->hist_t[i], zb = ws->hist_z[i], vb = ws->hist_v[i];

			if (!(za < level) || !(tb > ta))
				return tb;
			return ta + hermite_cross(za, va, zb, vb, tb - ta, level) * (tb - ta);
		}
	}
	return tmax_alt;
}

/* The loop's own state beyond the step: what the track, the maximum altitude and the float time
 * need, and the hit of the last accepted step. */
struct fly {
	double zmax, tmax_alt, next_track;
	double t_start;          /* s after launch: 0, or the start state's */
	double v_start;          /* dz/dt there */
	struct bmc_flight_hit hit;
};

/* What fly_on returns besides a failure's status. */
enum { FLY_LANDED = 100, FLY_PAUSED = 101 };

/* Flies on from st until the landing (FLY_LANDED) or, before the descent, until a step ends at
 * c->t_pause (FLY_PAUSED, before that step's events are acted on). act_first: the events of the
 * last accepted step (fs->hit) are still to be acted on. */
static int
fly_on(struct bmc_flight_ctx *c, struct bmc_flight_step *st, const struct bmc_flight_setup *s,
       const struct bmc_member *mem, bmc_flight_ws *ws, struct bmc_flight_result *res,
       bmc_track *track, struct fly *fs, int act_first, double t_max, char **cause)
{
	int rc;

	for (;;) {
		if (!act_first) {
			if (s->cancel != NULL && __atomic_load_n(s->cancel, __ATOMIC_RELAXED)) {
				res->end = BMC_END_CANCELLED;
				bmc_cause_set(cause, "the flight was cancelled.");
				return BMC_ECANCEL;
			}
			if (st->t >= t_max) {
				res->end = BMC_END_TIMEOUT;
				bmc_cause_set(cause, "the balloon is still aloft %.1f h after launch "
					      "(flight.max_duration_s = %g s); no landing was found.",
					      st->t / 3600.0, t_max);
				return BMC_EFAIL;
			}
			rc = bmc_flight_step_take(c, st, bmc_flight_event_next_time(c, st->t, t_max),
						  &fs->hit, res, cause);
			if (rc == BMC_FLIGHT_RETRY)
				continue;
			if (rc != BMC_OK)
				return rc;
			if ((rc = step_record(c, st, ws, res, track, &fs->next_track, &fs->zmax,
					      &fs->tmax_alt, cause)) != BMC_OK)
				return rc;
			if (!c->descent && st->t >= c->t_pause - 1e-9 && fs->hit.kind != BMC_FEV_LANDING)
				return FLY_PAUSED;
		}
		act_first = 0;
		rc = bmc_flight_event_act(c, st, &fs->hit, mem, res);
		if (rc == BMC_FNEXT_LANDED) {
			if (track != NULL) {
				struct bmc_track_point *p;

				if (track_push(c, track, st->t, st->y) != 0)
					return track_oom(cause);
				p = bmc_track_last(track);
				p->phase = BMC_PHASE_LANDED;
				p->vz_ms = st->f[Z];
			}
			return FLY_LANDED;
		}
		if (rc == BMC_FNEXT_RESTART)
			continue;
		if (bmc_flight_dynamics_switch(c, st)) {
			bmc_flight_error_scales(c, st);
			bmc_flight_rhs(c, st->t, st->y, st->f, &st->ax);
			st->h = fmin(st->h, c->dyn ? 3.0 * st->ax.tau : st->h);
		}
		if (bmc_flight_film_switch(c, st)) {
			bmc_flight_error_scales(c, st);
			bmc_flight_rhs(c, st->t, st->y, st->f, &st->ax);
		}
	}
}

/* The end of a landed flight: its maximum altitude, float time and evaluations. */
static void
fly_finish(const struct bmc_flight_ctx *c, const bmc_flight_ws *ws, const struct fly *fs,
	   double z_start, struct bmc_flight_result *res, bmc_track *track)
{
	res->max_altitude_m = fs->zmax;
	res->float_time_s = z_start >= 0.99 * fs->zmax ? fs->t_start
			    : float_time(ws, fs->t_start, z_start, fs->v_start, fs->zmax, fs->tmax_alt);
	res->rhs_evals = c->rhs_evals;
	if (track != NULL)
		bmc_track_mark_float(track, res->float_time_s);
}

/* The context and the first state of a flight: from the launch site, or from setup->start. */
static int
fly_begin(struct bmc_flight_ctx *c, struct bmc_flight_step *st, struct fly *fs,
	  const struct bmc_flight_setup *s, const struct bmc_member *mem, bmc_flight_ws *ws,
	  const bmc_wind_pert *pert, double t_max, struct bmc_flight_result *res, bmc_track *track,
	  char **cause)
{
	const struct bmc_mission *m = s->mission;
	int rc;

	memset(res, 0, sizeof *res);
	memset(st, 0, sizeof *st);
	memset(fs, 0, sizeof *fs);
	ws->nhist = 0;
	bmc_track_clear(track);
	if ((rc = ctx_init(c, s, mem, pert, t_max, res, cause)) != BMC_OK)
		return rc;
	st->rtol = m->flight.rtol > 0 ? m->flight.rtol : DEFAULT_RTOL;
	st->rtol *= s->rtol_scale > 0 ? s->rtol_scale : 1.0;
	if (s->start != NULL)
		rc = bmc_flight_start_state(c, s, mem, st, res, cause);
	else
		rc = launch(c, s, mem, st, res, track, cause);
	if (rc != BMC_OK)
		return rc;
	if (s->start != NULL && track != NULL && track_push(c, track, st->t, st->y) != 0)
		return track_oom(cause);
	fs->zmax = st->y[Z];
	fs->tmax_alt = st->t;
	fs->next_track = st->t + TRACK_DT;
	fs->t_start = st->t;
	fs->v_start = st->f[Z];
	res->termination_time_s = NAN;
	return BMC_OK;
}

int
bmc_flight_run(const struct bmc_flight_setup *s, const struct bmc_member *mem,
	       const bmc_wind_pert *pert, bmc_flight_ws *ws, struct bmc_flight_result *res,
	       bmc_track *track, char **cause)
{
	const struct bmc_mission *m = s->mission;
	struct bmc_flight_ctx c;
	struct bmc_flight_step st;
	struct fly fs;
	double t_max, z0;
	int rc, act;

	t_max = m->flight.max_duration_s > 0 ? m->flight.max_duration_s : DEFAULT_MAX_DURATION;
	if (s->stop_s > 0 && s->stop_s < t_max)
		t_max = s->stop_s;
	if ((rc = fly_begin(&c, &st, &fs, s, mem, ws, pert, t_max, res, track, cause)) != BMC_OK)
		return rc;
	z0 = st.y[Z];
	/* a start at or after the termination descends at once */
	act = s->start != NULL && st.t >= c.t_term - 1e-9;
	fs.hit.kind = BMC_FEV_NONE;
	fs.hit.gl = -HUGE_VAL;
	rc = fly_on(&c, &st, s, mem, ws, res, track, &fs, act, t_max, cause);
	if (rc != FLY_LANDED)
		return rc;
	fly_finish(&c, ws, &fs, s->start != NULL ? z0 : m->launch.elevation_m, res, track);
	return BMC_OK;
}

int
bmc_flight_run_cutdowns(const struct bmc_flight_setup *s, const struct bmc_member *mem,
			const bmc_wind_pert *pert, bmc_flight_ws *ws, const double *times, int n,
			struct bmc_flight_result *res, bmc_track *up_track, bmc_track *const *down,
			char **cause)
{
	const struct bmc_mission *m = s->mission;
	struct bmc_flight_ctx c, cd;
	struct bmc_flight_step st, sd;
	struct fly fs, fd;
	struct bmc_flight_result up;
	double t_max, z0;
	int rc, k, act;

	t_max = m->flight.max_duration_s > 0 ? m->flight.max_duration_s : DEFAULT_MAX_DURATION;
	for (k = 0; down != NULL && k < n; k++)
		bmc_track_clear(down[k]);
	rc = fly_begin(&c, &st, &fs, s, mem, ws, pert, t_max, &up, up_track, cause);
	for (k = 0; rc != BMC_OK && k < n; k++)
		res[k] = up;
	if (rc != BMC_OK)
		return rc;
	z0 = s->start != NULL ? st.y[Z] : m->launch.elevation_m;
	/* the candidates replace the mission's termination */
	c.term_alt = 0;
	c.t_term = HUGE_VAL;
	fs.hit.kind = BMC_FEV_NONE;
	fs.hit.gl = -HUGE_VAL;
	act = 0;
	for (k = 0; k < n; k++) {
		c.t_pause = times[k];
		if (!(st.t < times[k] - 1e-9) && !c.descent) {
			/* at or before the start: descend from the start itself */
			rc = FLY_PAUSED;
		} else {
			rc = fly_on(&c, &st, s, mem, ws, &up, up_track, &fs, act, t_max, cause);
		}
		if (rc == FLY_LANDED) {
			/* down by itself before this candidate: every later one lands there too (its
			 * whole track is up_track's; the later descents' tracks stay empty) */
			fly_finish(&c, ws, &fs, z0, &up, up_track);
			for (; k < n; k++)
				res[k] = up;
			return BMC_OK;
		}
		if (rc != FLY_PAUSED) {
			for (; k < n; k++)
				res[k] = up;
			return rc;
		}
		/* the descent from the state at times[k], on copies */
		cd = c;
		sd = st;
		fd = fs;
		res[k] = up;
		cd.t_term = st.t;
		cd.t_pause = HUGE_VAL;
		rc = fly_on(&cd, &sd, s, mem, ws, &res[k], down != NULL ? down[k] : NULL, &fd, 1, t_max,
			    cause);
		if (rc == FLY_LANDED) {
			fly_finish(&cd, ws, &fd, z0, &res[k], down != NULL ? down[k] : NULL);
		} else if (rc == BMC_ECANCEL) {
			for (; k < n; k++)
				res[k].end = BMC_END_CANCELLED;
			return rc;
		}
		act = 1;
	}
	return BMC_OK;
}
