/* Private to the flight module (flight.c, integrator.c, events.c, dynamics.c, track.c): the state
 * vector, the context of one flight and the functions the files share. Nothing outside them uses it. */
#ifndef BMC_FLIGHT_INT_H
#define BMC_FLIGHT_INT_H

#include "flight/flight.h"
#include "mission/mission.h"
#include "physics/envelope.h"
#include "physics/solar.h"
#include "physics/thermal.h"
#include "weather/weather.h"

/* The state: lat, lon (deg, WGS84 geodetic), z (geometric m), T_gas, T_film (K), M_gas (kg), and
 * while the velocity is a state (ctx.dyn) vx, vy, vz (m/s). */
enum { LAT, LON, Z, TG, TF, MG, VX, VY, VZ, NSTATE };

#define BMC_FLIGHT_EVENT_TOL_S 1e-4 /* how closely an event's time is located */
#define BMC_FLIGHT_RETRY (-1)       /* bmc_flight_step_take: rejected, try again */

/* What one right-hand-side evaluation also reports. */
struct bmc_flight_aux {
	double vz, volume, m_eff, t_air, p, rho;
	double vx, vy;           /* the horizontal velocity used */
	double tau;              /* the drag's velocity relaxation time m_v / (k |V_rel|), s */
	double vz_qs;            /* with velocity states: the quasi-steady vz */
	double t_film;           /* the film temperature used (K): y[TF], or the quasi-steady film's */
	double t_film_b;         /* the quasi-steady film: the root of its heat balance (K) */
	double tau_film;         /* the film's thermal time constant c_f m_f / -(dQ_net/dT_film), s */
	double dtb_dtgas, dtb_dtair; /* the quasi-steady film: T_b's sensitivities */
	double dta_dt;           /* the air temperature's rate of change along the path, K/s */
	double k_gas, pr_gas;    /* the gas's conductivity and Prandtl number the heat flows used */
};

/* Everything one flight needs; lives on the stack of bmc_flight_run. */
struct bmc_flight_ctx {
	const struct bmc_mission *m;
	const bmc_weather *w;
	const bmc_wind_pert *pert;
	struct bmc_wx_cursor cur;
	struct bmc_thermal_film film;
	double r_gas, cp_gas, gamma;
	double vmax, cd, cvm, m_film, m_payload;
	double t0;                   /* launch time, unix s */
	double t_ground_k;           /* the ground's IR temperature, with the member's shift */
	double albedo;               /* the member's albedo */
	int gas, kinematic, descent, floating_kin, fail;
	int mode;                    /* enum bmc_dynamics */
	int dyn;                     /* vx, vy, vz are states now (always with BMC_DYN_FULL) */
	double cda_descent;          /* the parachute's drag area, set at termination */
	struct bmc_envelope_bubble bub;   /* the geometry: bub.shapes set for the ascent shapes */
	int achab;                   /* balloon.drag_model = achab: eq. (11) */
	double achab_kcd, achab_k1, achab_k2, achab_a0; /* its constants, A_top at launch */
	double cd_factor;            /* the member's drag over the mission's (scales either model) */
	double valve_rate;           /* kg/s out while a valve is open */
	double m_floor;              /* the valves close when the gas falls to this (kg) */
	double sun_k;                /* anchor hour of the cached ephemeris */
	struct bmc_sun sun_a, sun_b;
	/* per anchor hour: sin and cos of the declination at both ends, the UTC day's start */
	double sd_a, cd_a, sd_b, cd_b, day0;
	/* The quasi-steady film (film_qs): T_film = T_b - tau dT_b/dt, dT_b/dt from the parabola
	 * through T_b at the last three anchors (the ends of accepted steps at least FILM_RATE_MIN_S
	 * apart; film_n of them, the newest last; with fewer, the slope film_rate0); the rate is
	 * film_ra + film_rb t, refitted when they change. */
	int film_qs, film_n;
	int film_cand;               /* the last step end had tau below the threshold, film a state */
	/* The balance's first guess in a step: T_b at its start (gb, t, gas and air temperatures
	 * gtg, gta) moved by its sensitivities to the gas and the air (gkg, gka) and by the rest of
	 * its rate (grest, K/s). */
	double film_gb, film_gt, film_gtg, film_gta, film_gkg, film_gka, film_grest, film_gtau;
	/* The stages inside a step (2 to 6, not its end): the quasi-steady film from that model
	 * (film_linear), and the aux's step-end quantities (tau, vz_qs) left out. */
	int inner;
	double film_gk, film_gpr;    /* the gas's conductivity and Prandtl number at the step start */
	double film_ge;              /* the exponent of the gas's conductivity in T (the flight's gas) */
	struct bmc_thermal_intake_model film_im; /* (B6) about the step start (the corrected model) */
	double film_t[3], film_b[3], film_rate0, film_ra, film_rb;
	int rhs_evals;
	double fail_lat, fail_lon, fail_z, fail_t;

	/* Events (events.c) */
	int orography;               /* the weather has a ground height */
	double ground_max;           /* above this (m) no ground or launch site matters to the events */
	double ground;               /* ground height under the last step's end */
	int term_alt;                /* termination by altitude */
	double t_term;               /* termination time, s after launch (HUGE_VAL for none) */
	double t_film_max;           /* film.max_temperature_k; 0: no limit */
	double t_pause;              /* the cut-down study stops here before the descent (HUGE_VAL) */
	double bias_e, bias_n;       /* the member's wind bias, m/s */
	int ev_done[BMC_MISSION_MAX_EVENTS];
	int valve_open[BMC_MISSION_MAX_EVENTS];
	double valve_end[BMC_MISSION_MAX_EVENTS];
};

/* The integration state and its step control. */
struct bmc_flight_step {
	double t, h;                 /* time (s after launch), the step being tried */
	double hnew;                 /* the step after an accepted one */
	double lerrold;              /* log of the last accepted error, at least 1e-4 (PI control) */
	int reject_run;              /* rejections in a row */
	double rtol, m0;             /* tolerance, launch gas mass (error scales) */
	double sc[NSTATE];           /* error scale per component (0: not integrated) */
	int n_act;                   /* components with a scale */
	double y[NSTATE], f[NSTATE];   /* state at t, f(t, y) */
	double y1[NSTATE], f1[NSTATE]; /* state at t + h, f(t + h, y1) */
	struct bmc_flight_aux ax;    /* what the last evaluation reported */
};

/* An event located inside a step. */
struct bmc_flight_hit {
	int kind;                    /* enum bmc_flight_event; BMC_FEV_NONE for none */
	int idx;                     /* the control event's index */
	double th;                   /* where in the step, 0..1 (2 for none) */
	double gl;                   /* the landing level at the step's end */
};

/* dynamics.c: dy/dt of the flight at (t, y); nonzero when the weather cannot be sampled (then
 * c->fail and the place are set). */
int bmc_flight_rhs(struct bmc_flight_ctx *c, double t, const double *y, double *f,
		   struct bmc_flight_aux *ax);
/* dynamics.c: the envelope's geometry at gas volume v. */
void bmc_flight_geometry(const struct bmc_flight_ctx *c, double v, struct bmc_envelope_geometry *g);
/* dynamics.c: the adaptive dynamics' handover between the velocity states and the reduction;
 * nonzero when it switched (then the error scales and f are to be renewed). */
int bmc_flight_dynamics_switch(struct bmc_flight_ctx *c, struct bmc_flight_step *st);
/* dynamics.c: the film's handover between its state and the quasi-steady film; nonzero when it
 * switched (then the error scales and f are to be renewed). */
int bmc_flight_film_switch(struct bmc_flight_ctx *c, struct bmc_flight_step *st);
/* dynamics.c: after an accepted step with the quasi-steady film: y[TF] and the film's rate. */
void bmc_flight_film_advance(struct bmc_flight_ctx *c, struct bmc_flight_step *st);

/* integrator.c: one Dormand-Prince 5(4) step of st->h from (st->t, st->y, st->f) into y1, f1;
 * *err is the scaled error norm. Nonzero when the weather failed. */
int bmc_flight_dp_step(struct bmc_flight_ctx *c, struct bmc_flight_step *st, double h, double *err);
/* integrator.c: an accepted step of at most st->h (not past tstop) in y1, f1, shortened to end on
 * the earliest event inside it (*hit). BMC_OK, BMC_FLIGHT_RETRY when the step was rejected (try again
 * with the new st->h), else a failure with res->end and *cause set. */
int bmc_flight_step_take(struct bmc_flight_ctx *c, struct bmc_flight_step *st, double tstop,
			 struct bmc_flight_hit *hit, struct bmc_flight_result *res, char **cause);
/* integrator.c: per-component error scales for the current phase and dynamics. */
void bmc_flight_error_scales(const struct bmc_flight_ctx *c, struct bmc_flight_step *st);
/* integrator.c: cubic Hermite interpolation of the step's state at t + th h. */
void bmc_flight_dense(const struct bmc_flight_step *st, double h, double th, double *out);
/* integrator.c: the altitude on the step at th. */
double bmc_flight_dense_z(const struct bmc_flight_step *st, double h, double th);
/* integrator.c: the first th in (0, 1] where z(th) - level changes sign (given it does). */
double bmc_flight_cross_z(const struct bmc_flight_step *st, double h, double level);
/* The same for state k (the dense output of y[k]) and its level. */
double bmc_flight_cross(const struct bmc_flight_step *st, double h, int k, double level);
double bmc_flight_dense_k(const struct bmc_flight_step *st, double h, double th, int k);
/* integrator.c: where in the step the altitude peaks, given vz goes from > 0 to <= 0. */
double bmc_flight_peak_th(const struct bmc_flight_step *st, double h);

/* events.c: the next scheduled time after st->t a step must not pass. */
double bmc_flight_event_next_time(const struct bmc_flight_ctx *c, double t, double t_max);
/* events.c: the earliest event inside the step (st->y .. st->y1 over h). */
void bmc_flight_event_find(struct bmc_flight_ctx *c, const struct bmc_flight_step *st, double h,
			   struct bmc_flight_hit *hit);
/* What the flight does after the actions at a step's end. */
enum bmc_flight_next { BMC_FNEXT_ON, BMC_FNEXT_LANDED, BMC_FNEXT_RESTART };
/* events.c: the actions at the end of an accepted step: landing, the start of the descent or of
 * the kinematic float, control events. Returns enum bmc_flight_next. */
int bmc_flight_event_act(struct bmc_flight_ctx *c, struct bmc_flight_step *st,
			 const struct bmc_flight_hit *hit, const struct bmc_member *mem,
			 struct bmc_flight_result *res);

/* flight.c: what the launch fixes for the whole flight: the valves' floor from the launch gas m0
 * and eq. (11)'s reference drag area, from the air at the launch site wx. */
void bmc_flight_launch_refs(struct bmc_flight_ctx *c, double m0, const struct bmc_wx *wx);
/* start.c: the state of a flight started from s->start (the member's offsets added): the gas and
 * film temperatures relaxed to their balance at that place, the gas the member's launch left
 * there, the control events before it applied. BMC_EFAIL with res->end and *cause when the place
 * is outside the weather or the balloon could not be there. */
int bmc_flight_start_state(struct bmc_flight_ctx *c, const struct bmc_flight_setup *s,
			   const struct bmc_member *mem, struct bmc_flight_step *st,
			   struct bmc_flight_result *res, char **cause);

/* track.c: room for one more point (the track grows by doubling); NULL when out of memory. */
struct bmc_track_point *bmc_track_append(bmc_track *t);
/* track.c: the last point, or NULL. */
struct bmc_track_point *bmc_track_last(bmc_track *t);
/* track.c: points of the ascent from t_float on are the float's. */
void bmc_track_mark_float(bmc_track *t, double t_float);

#endif
