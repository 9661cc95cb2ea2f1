/* The weather model: standard atmosphere, uniform wind, or gridded GRIB2 forecasts, read once and
 * shared read-only by every thread; per-member wind perturbations applied on the fly. */
#ifndef BMC_WEATHER_H
#define BMC_WEATHER_H

#include <stddef.h>
#include <stdint.h>

struct bmc_mission;

typedef struct bmc_weather bmc_weather;
typedef struct bmc_wind_pert bmc_wind_pert;

/* The air at one point. */
struct bmc_wx {
	double u_ms;          /* east */
	double v_ms;          /* north */
	double w_ms;          /* up */
	double temperature_k;
	double pressure_pa;
	double density_kgm3;
	/* Gradients of the sampled field (the interpolation's own, exact for it; 0 where it is
	 * constant): for the flight's first-order velocity lag and vertical acceleration. */
	double du_dz, dv_dz;          /* 1/s, at constant position and time */
	double du_dt, dv_dt;          /* m/s^2, at a fixed point */
	double du_dlat, dv_dlat;      /* m/s per degree of latitude */
	double du_dlon, dv_dlon;      /* m/s per degree of longitude */
	double dtemp_dz;              /* K/m */
};

/* The grid cell a cursor last sampled (weather_grid.c fills and reads it). Per valid time around
 * the sample and corner, the column between its two bracketing levels is a line in z,
 * A + B z per field (u, v, ln p, T, w): kept with its bracket and the heights lo <= z < hi where
 * the bracket holds; c holds the bilinear combination of the four corners' lines, valid for
 * zlo <= z < zhi (where every corner keeps its bracket). All of it is a function of the cell, the
 * brackets and the perturbation draw only (never of the heights sampled before), so a flight
 * stays a pure function of its inputs. */
#define BMC_WX_CELL_FIELDS 6 /* 5 and a pad: the fields of one coefficient are side by side */
struct bmc_wx_cell {
	int ok;
	int j, i, i1, it, im, ns;
	const void *grid;
	uint64_t pert_serial;
	double zlo, zhi;
	int k[2][4];
	double lo[2][4], hi[2][4];
	double ab[2][4][2][BMC_WX_CELL_FIELDS];
	double c[2][8][BMC_WX_CELL_FIELDS];
};

/* A per-flight cache of grid indices so consecutive samples skip the searches; zero it to start. */
struct bmc_wx_cursor {
	int ilat, ilon, itime, ilev_lo, ilev_hi, member;
	int valid;
	struct bmc_wx_cell cell;
};

/* What the data cover. */
struct bmc_wx_extent {
	int gridded;          /* 0 for standard/uniform */
	double lat_min, lat_max, lon_min, lon_max; /* lon in the data's convention */
	int global_lon;       /* 1 when the grid wraps around in longitude */
	double time_min, time_max; /* valid times, seconds since the epoch */
	int ntimes, nlevels, nmembers;
	double top_pa;        /* lowest pressure level */
	int has_orography, has_land_mask, has_w;
	double ground_max_m;   /* no ground height the data give is above this */
};

/* One weather file as read, for provenance. */
#define BMC_WX_FILE_TIMES 16
struct bmc_wx_file {
	char path[1024];
	char model[64];          /* "GFS (NCEP)", "GEFS (NCEP)", else "centre C, process N" */
	double cycle;            /* the forecast's reference time (s since the epoch), NaN if mixed */
	int ntimes;              /* distinct valid times (the first BMC_WX_FILE_TIMES are listed) */
	double valid[BMC_WX_FILE_TIMES];
	double hours[BMC_WX_FILE_TIMES]; /* forecast hours of those valid times */
	char grid[160];          /* e.g. "regular_ll 144 x 73, 2.5 x 2.5 deg, 90 S to 90 N, 0 to 357.5 E" */
	int messages;            /* messages read from it */
};

/* Forecast age of one flight: the largest gap between a time in [t_from, t_to] and the nearest
 * valid time of the data (a single valid time is a steady field: the gap is the distance to it). */
struct bmc_wx_age {
	double gap_h;            /* hours; 0 for the standard and uniform weather */
	double at;               /* the time of the flight where the gap is largest */
	double nearest;          /* the valid time nearest to it */
	const char *file;        /* the file holding that valid time ("" when not gridded) */
	int steady;              /* the data hold a single valid time */
};

bmc_weather *bmc_weather_standard_alloc(void);
bmc_weather *bmc_weather_uniform_alloc(double wind_east_ms, double wind_north_ms);
/* Reads GRIB2 files (eccodes, one thread) into plain arrays. */
int bmc_weather_grib_alloc(const char *const *files, int nfiles, bmc_weather **out, char **cause);
/* The same; plausibility_warn = 1 turns an implausible field (see plausible.c) from an error
 * into a warning kept with the weather (bmc_weather_notes). bmc_weather_grib_alloc refuses it. */
int bmc_weather_grib_open(const char *const *files, int nfiles, int plausibility_warn,
			  bmc_weather **out, char **cause);
/* The weather a mission names (weather.plausibility chooses error or warning). */
int bmc_weather_from_mission(const struct bmc_mission *m, bmc_weather **out, char **cause);
void bmc_weather_free(bmc_weather *w);

/* Samples the air at (lat, lon, geometric z, t). pert may be NULL. Returns BMC_OK, or BMC_EFAIL when
 * the point is outside the data (never NaN). Allocates nothing. */
int bmc_weather_sample(const bmc_weather *w, const bmc_wind_pert *pert, struct bmc_wx_cursor *cur,
		       double lat, double lon, double z_m, double t, struct bmc_wx *out);
/* Ground height (m, geometric) and land fraction (0..1, or -1 when the data have no land mask). */
int bmc_weather_ground(const bmc_weather *w, double lat, double lon, double *ground_m,
		       double *land_fraction);
/* A land fraction at or above this is land, below it sea. */
#define BMC_WEATHER_LAND_FRACTION 0.5
/* The surface of a land fraction: 1 land, 0 sea, -1 unknown (below 0: no land mask). */
static inline int
bmc_weather_surface(double land_fraction)
{
	return land_fraction < 0 ? -1 : land_fraction >= BMC_WEATHER_LAND_FRACTION;
}
/* Checks that a launch point and time are inside the data; fills a sentence otherwise. */
int bmc_weather_check_launch(const bmc_weather *w, double lat, double lon, double t, char **cause);
void bmc_weather_extent(const bmc_weather *w, struct bmc_wx_extent *e);
/* The files read (0 for standard/uniform weather) and their descriptions. */
int bmc_weather_file_count(const bmc_weather *w);
const struct bmc_wx_file *bmc_weather_file(const bmc_weather *w, int i);
/* What was found wrong with the data and let through (weather.plausibility = warn), or NULL. */
const char *bmc_weather_notes(const bmc_weather *w);
/* The forecast age of a flight flying from t_from to t_to (seconds since the epoch). */
void bmc_weather_age(const bmc_weather *w, double t_from, double t_to, struct bmc_wx_age *a);
/* Judges an age against max_gap_h: returns 0 and leaves buf empty when there is nothing to say;
 * 1 with a warning in buf (a steady field used away from its time, or a gap past the limit that
 * allow_stale lets through); -1 with the error in buf when the gap is past the limit and not
 * allowed. The text names the hours, the valid time, the file and the limit. */
int bmc_weather_age_judge(const struct bmc_wx_age *a, double max_gap_h, int allow_stale,
			  char *buf, size_t len);
/* A sentence saying why (lat, lon, z, t) could not be sampled. */
void bmc_weather_explain(const bmc_weather *w, double lat, double lon, double z_m, double t,
			 char **cause);

/* Wind perturbation modes (see balloonmc-mission(5), [uncertainty] wind). */
struct bmc_wind_pert_spec {
	int mode;             /* enum bmc_wind_mode */
	double fraction;      /* paper: Uniform(-f, f) times the level's max |u| or |v| in the box */
	double box[4];        /* south, north, west, east */
	double sd_ms;         /* correlated */
	double length_km;     /* correlated, calibrated: horizontal and vertical lengths */
	double height_m;
	/* calibrated */
	double time_h;        /* time correlation */
	double lead_h;        /* lead time at launch; NaN: launch minus the weather's cycle */
	double launch_t;      /* seconds since the epoch */
	double span_s;        /* the field's time lattice spans launch - 1 h .. launch + span_s */
	int nlevels;          /* 0: the built-in table (wind_calib.c); else per-level sds ... */
	double lev_hpa[32], lev_sd[32];
	double lev_lead_h;    /* ... that hold at this lead time (scaled by the table's growth) */
};

/* The calibrated wind error: per-component sd (m/s) at pressure p_hpa and lead time lead_h (h)
 * of the built-in table (spec NULL or spec->nlevels 0) or of spec's levels scaled by the
 * table's growth with lead time. Linear in lead time and in log pressure between the table's
 * points, held beyond its ends. */
double bmc_wind_calib_sd(const struct bmc_wind_pert_spec *spec, double p_hpa, double lead_h);
/* The built-in table: its pressures (hPa), lead times (h) and vector RMS errors (m/s,
 * [level][lead]); returns the number of levels, *nlead the number of lead times. */
int bmc_wind_calib_table(const double **p_hpa, const double **lead_h, const double **vrms,
			 int *nlead);
/* Where the built-in table's numbers come from (one paragraph). */
const char *bmc_wind_calib_source(void);
/* What several forecasts of one valid time say about the forecast wind error (wind_error.c):
 * the spread of u and v about their mean (per component, pooled over the grid and with n - 1)
 * per level, and the correlation lengths of the departures, on a Gaussian correlation
 * exp(-d^2 / 2 L^2) fitted at one lag north-south, east-west and between adjacent levels. */
#define BMC_WIND_ERROR_MAX_LEV 64
struct bmc_wind_error {
	int nforecasts;          /* files x members */
	int nlev;
	double hpa[BMC_WIND_ERROR_MAX_LEV];
	double sd_ms[BMC_WIND_ERROR_MAX_LEV];
	int nodes;               /* grid nodes per level */
	double length_km;        /* the mean of the north-south and east-west lengths */
	double length_ns_km, length_ew_km;
	double height_m;         /* NaN when it cannot be fitted */
	double valid;            /* the common valid time (s since the epoch) */
	double lead_h;           /* the mean lead time of the forecasts (valid - cycle) */
	double lead_min_h, lead_max_h;
};
/* Reads the files (each one or more members) and estimates; at least two forecasts of one valid
 * time on one grid. Fails with BMC_EINPUT and a sentence naming the file otherwise. */
int bmc_wind_error_estimate(const char *const *files, int nfiles, struct bmc_wind_error *out,
			    char **cause);

/* The lead time (h) of the flight launched at t with spec: spec->lead_h, or t minus the newest
 * cycle of w's files (0 when the weather has no cycle). */
double bmc_wind_lead_at_launch(const bmc_weather *w, const struct bmc_wind_pert_spec *spec);

/* The spec of a mission's [uncertainty] wind keys; a wind_box of all zeros becomes the thesis's
 * box around the launch: latitude +-2 degrees, longitude +-5 degrees (33-37 N, 122-132 E at Goheung). */
void bmc_wind_pert_spec_from_mission(const struct bmc_mission *m, struct bmc_wind_pert_spec *spec);
/* A per-thread workspace holding one member's perturbation table. paper: on gridded data the
 * table holds the grid nodes inside the box and every level; on standard/uniform weather a
 * synthetic 0.5-degree lattice over the box at the standard heights of the 26 levels 1000..10 hPa
 * (calm air gives a zero perturbation). correlated: a lattice over the box (see wind_perturb.c).
 * ensemble: fails with BMC_EINPUT unless the data hold several members. */
int bmc_wind_pert_alloc(const bmc_weather *w, const struct bmc_wind_pert_spec *spec,
			bmc_wind_pert **out, char **cause);
/* Draws member's perturbation; it depends only on (seed, member). */
int bmc_wind_pert_draw(bmc_wind_pert *p, uint64_t seed, uint64_t member);
/* The weather member a draw picked (ensemble mode; an index 0..nmembers-1, the order of the
 * data's perturbationNumber values), else 0. bmc_weather_sample uses it when pert is an
 * ensemble draw, and cursor.member otherwise. */
int bmc_wind_pert_member(const bmc_wind_pert *p);
void bmc_wind_pert_free(bmc_wind_pert *p);

#endif
