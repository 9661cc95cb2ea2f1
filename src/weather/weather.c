/* The weather interface: the standard atmosphere (calm), a uniform wind over it, or gridded
 * GRIB data; a switch on the kind. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "weather/atmosphere.h"
#include "base/cause.h"
#include "mission/mission.h"
#include "weather/weather.h"
#include "weather/weather_int.h"

static bmc_weather *
weather_new(int kind)
{
	bmc_weather *w = calloc(1, sizeof *w);

	if (w != NULL)
		w->kind = kind;
	return w;
}

bmc_weather *
bmc_weather_standard_alloc(void)
{
	return weather_new(BMC_WK_STANDARD);
}

bmc_weather *
bmc_weather_uniform_alloc(double wind_east_ms, double wind_north_ms)
{
	bmc_weather *w = weather_new(BMC_WK_UNIFORM);

	if (w != NULL) {
		w->wind_east_ms = wind_east_ms;
		w->wind_north_ms = wind_north_ms;
	}
	return w;
}

int
bmc_weather_grib_open(const char *const *files, int nfiles, int plausibility_warn,
		      bmc_weather **out, char **cause)
{
	bmc_weather *w;
	char *why = NULL;
	int rc, hard = 0;

	*out = NULL;
	if ((w = weather_new(BMC_WK_GRID)) == NULL) {
		bmc_cause_set(cause, "out of memory while reading the weather files.");
		return BMC_ENOMEM;
	}
	rc = bmc_grib_load(files, nfiles, &w->grid, cause);
	if (rc != BMC_OK) {
		free(w);
		return rc;
	}
	if (bmc_grid_check_plausible(w->grid, &hard, &why) != BMC_OK) {
		if (hard || !plausibility_warn) {
			if (!hard)
				bmc_cause_set(cause, "%s Set weather.plausibility = warn to fly such "
					      "data with a warning.", why);
			else
				bmc_cause_set(cause, "%s", why);
			free(why);
			bmc_weather_free(w);
			return BMC_EINPUT;
		}
		w->notes = why;
	}
	*out = w;
	return BMC_OK;
}

int
bmc_weather_grib_alloc(const char *const *files, int nfiles, bmc_weather **out, char **cause)
{
	return bmc_weather_grib_open(files, nfiles, 0, out, cause);
}

int
bmc_weather_from_mission(const struct bmc_mission *m, bmc_weather **out, char **cause)
{
	const char *files[BMC_MISSION_MAX_FILES];
	int i;

	*out = NULL;
	switch (m->weather.source) {
	case BMC_WX_STANDARD:
		*out = bmc_weather_standard_alloc();
		break;
	case BMC_WX_UNIFORM:
		*out = bmc_weather_uniform_alloc(m->weather.wind_east_ms, m->weather.wind_north_ms);
		break;
	case BMC_WX_GFS:
		if (m->weather.nfiles < 1) {
			bmc_cause_set(cause, "%s: [weather] source = gfs needs files = one or more GRIB "
				      "files; none was given.", m->path[0] ? m->path : "the mission");
			return BMC_EINPUT;
		}
		for (i = 0; i < m->weather.nfiles && i < BMC_MISSION_MAX_FILES; i++)
			files[i] = m->weather.files[i];
		return bmc_weather_grib_open(files, i, m->weather.plausibility_warn, out, cause);
	default:
		bmc_cause_set(cause, "%s: weather.source is not standard, uniform or gfs.",
			      m->path[0] ? m->path : "the mission");
		return BMC_EINPUT;
	}
	if (*out == NULL) {
		bmc_cause_set(cause, "out of memory while making the weather.");
		return BMC_ENOMEM;
	}
	return BMC_OK;
}

void
bmc_weather_free(bmc_weather *w)
{
	if (w == NULL)
		return;
	bmc_grid_free(w->grid);
	free(w->notes);
	free(w);
}

/* The standard atmosphere, calm or with the uniform wind, and a synthetic perturbation. */
static int
sample_standard(const bmc_weather *w, const bmc_wind_pert *pert, double lat, double lon,
		double z_m, double t, struct bmc_wx *out)
{
	struct bmc_atm a, a1;
	double du = 0.0, dv = 0.0, grad[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };

	if (!(z_m >= -2000.0 && z_m <= 200000.0) || !(lat >= -90.0 && lat <= 90.0) ||
	    bmc_atm_standard(z_m, &a) != 0)
		return BMC_EFAIL;
	if (pert != NULL && pert->drawn && pert->mode != BMC_WIND_ENSEMBLE)
		bmc_wind_pert_eval_grad(pert, lat, lon, z_m, t, &du, &dv, grad);
	/* the lapse rate over 10 m (the layers are linear in geopotential height) */
	out->dtemp_dz = bmc_atm_standard(z_m + 10.0, &a1) == 0 ?
			(a1.temperature_k - a.temperature_k) / 10.0 : 0.0;
	out->du_dz = grad[0];
	out->dv_dz = grad[1];
	out->du_dlat = grad[2];
	out->dv_dlat = grad[3];
	out->du_dlon = grad[4];
	out->dv_dlon = grad[5];
	out->du_dt = out->dv_dt = 0.0;
	out->u_ms = w->wind_east_ms + du;
	out->v_ms = w->wind_north_ms + dv;
	out->w_ms = 0.0;
	out->temperature_k = a.temperature_k;
	out->pressure_pa = a.pressure_pa;
	out->density_kgm3 = a.density_kgm3;
	return BMC_OK;
}

int
bmc_weather_sample(const bmc_weather *w, const bmc_wind_pert *pert, struct bmc_wx_cursor *cur,
		   double lat, double lon, double z_m, double t, struct bmc_wx *out)
{
	if (w->kind == BMC_WK_GRID)
		return bmc_grid_sample(w->grid, pert, cur, lat, lon, z_m, t, out);
	return sample_standard(w, pert, lat, lon, z_m, t, out);
}

int
bmc_weather_ground(const bmc_weather *w, double lat, double lon, double *ground_m,
		   double *land_fraction)
{
	if (w->kind == BMC_WK_GRID)
		return bmc_grid_ground(w->grid, lat, lon, ground_m, land_fraction);
	*ground_m = 0.0;
	*land_fraction = -1.0;
	return BMC_OK;
}

/* The data's coverage as text: "latitudes A..B, longitudes C..D (global), valid times ...". */
static void
coverage_text(const struct bmc_grid *g, char *buf, size_t len)
{
	char t0[32], t1[32];

	bmc_grib_time_text(g->times[0], t0, sizeof t0);
	bmc_grib_time_text(g->times[g->ntime - 1], t1, sizeof t1);
	if (g->global_lon)
		snprintf(buf, len, "latitudes %g to %g and every longitude", g->lat0,
			 g->lat0 + (g->nlat - 1) * g->dlat);
	else
		snprintf(buf, len, "latitudes %g to %g and longitudes %g to %g east", g->lat0,
			 g->lat0 + (g->nlat - 1) * g->dlat, g->lon0, g->lon0 + (g->nlon - 1) * g->dlon);
	if (g->ntime > 1) {
		size_t n = strlen(buf);

		snprintf(buf + n, len - n, ", valid times %s to %s", t0, t1);
	}
}

int
bmc_weather_check_launch(const bmc_weather *w, double lat, double lon, double t, char **cause)
{
	const struct bmc_grid *g = w->grid;
	char cov[256], ts[32];
	int j, i, i1;
	double fy, fx;

	if (!(lat >= -90.0 && lat <= 90.0) || !isfinite(lon)) {
		bmc_cause_set(cause, "the launch point %g N %g E is not a valid position; latitudes "
			      "are -90 to 90.", lat, lon);
		return BMC_EINPUT;
	}
	if (w->kind != BMC_WK_GRID)
		return BMC_OK;
	coverage_text(g, cov, sizeof cov);
	if (bmc_grid_locate(g, lat, lon, &j, &i, &i1, &fy, &fx) != 0) {
		bmc_cause_set(cause, "%s: the launch point %.4f N %.4f E is outside the weather data, "
			      "which cover %s; use data that cover the site, or launch inside the "
			      "grid.", g->first_file, lat, lon, cov);
		return BMC_EINPUT;
	}
	if (g->ntime > 1 && (t < g->times[0] || t > g->times[g->ntime - 1])) {
		bmc_grib_time_text(t, ts, sizeof ts);
		bmc_cause_set(cause, "%s: the launch time %s is outside the weather data, which cover "
			      "%s; add forecast files that cover it, or launch inside that range.",
			      g->first_file, ts, cov);
		return BMC_EINPUT;
	}
	return BMC_OK;
}

void
bmc_weather_extent(const bmc_weather *w, struct bmc_wx_extent *e)
{
	const struct bmc_grid *g = w->grid;

	memset(e, 0, sizeof *e);
	if (w->kind != BMC_WK_GRID) {
		e->lat_min = -90.0;
		e->lat_max = 90.0;
		e->lon_min = -180.0;
		e->lon_max = 180.0;
		e->global_lon = 1;
		e->time_min = -INFINITY;
		e->time_max = INFINITY;
		e->ntimes = 1;
		e->nmembers = 1;
		return;
	}
	e->gridded = 1;
	e->lat_min = g->lat0;
	e->lat_max = g->lat0 + (g->nlat - 1) * g->dlat;
	e->lon_min = g->lon0;
	e->lon_max = g->lon0 + (g->nlon - 1) * g->dlon;
	e->global_lon = g->global_lon;
	e->time_min = g->times[0];
	e->time_max = g->times[g->ntime - 1];
	e->ntimes = g->ntime;
	e->nlevels = g->nlev;
	e->nmembers = g->nmem;
	e->top_pa = g->lev_pa[g->nlev - 1];
	e->has_orography = g->orog != NULL;
	e->ground_max_m = g->orog_max;
	e->has_land_mask = g->lsm != NULL;
	e->has_w = g->has_w;
}

int
bmc_weather_file_count(const bmc_weather *w)
{
	return w->kind == BMC_WK_GRID ? w->grid->nfiles : 0;
}

const struct bmc_wx_file *
bmc_weather_file(const bmc_weather *w, int i)
{
	return w->kind == BMC_WK_GRID && i >= 0 && i < w->grid->nfiles ? &w->grid->files[i] : NULL;
}

const char *
bmc_weather_notes(const bmc_weather *w)
{
	return w->notes;
}

/* Distance from t to the nearest valid time; *it gets its index. */
static double
nearest_gap(const struct bmc_grid *g, double t, int *it)
{
	int k, best = 0;

	for (k = 1; k < g->ntime; k++)
		if (fabs(t - g->times[k]) < fabs(t - g->times[best]))
			best = k;
	*it = best;
	return fabs(t - g->times[best]);
}

void
bmc_weather_age(const bmc_weather *w, double t_from, double t_to, struct bmc_wx_age *a)
{
	const struct bmc_grid *g = w->grid;
	double cand[2 + 2 * 64], gap, best = -1.0;
	int n = 0, k, it, fi, bi = 0;

	memset(a, 0, sizeof *a);
	a->file = "";
	a->at = t_from;
	a->nearest = t_from;
	if (w->kind != BMC_WK_GRID)
		return;
	if (t_to < t_from)
		t_to = t_from;
	/* The distance to the nearest valid time is largest at an end of the flight or halfway
	 * between two neighbouring valid times inside it. */
	cand[n++] = t_from;
	cand[n++] = t_to;
	for (k = 0; k + 1 < g->ntime && n < (int)(sizeof cand / sizeof cand[0]); k++) {
		double mid = 0.5 * (g->times[k] + g->times[k + 1]);

		if (mid > t_from && mid < t_to)
			cand[n++] = mid;
	}
	for (k = 0; k < n; k++) {
		gap = nearest_gap(g, cand[k], &it);
		if (gap > best) {
			best = gap;
			bi = it;
			a->at = cand[k];
		}
	}
	a->gap_h = best / 3600.0;
	a->nearest = g->times[bi];
	a->steady = g->ntime == 1;
	fi = g->time_file[bi];
	a->file = fi >= 0 && fi < g->nfiles ? g->files[fi].path : g->first_file;
}

int
bmc_weather_age_judge(const struct bmc_wx_age *a, double max_gap_h, int allow_stale, char *buf,
		      size_t len)
{
	char tn[32], ta[32];
	int past = a->gap_h > max_gap_h;

	buf[0] = '\0';
	/* a steady field used within a few minutes of its time says nothing worth a warning */
	if (!past && !(a->steady && a->gap_h > 0.1))
		return 0;
	bmc_grib_time_text(a->nearest, tn, sizeof tn);
	bmc_grib_time_text(a->at, ta, sizeof ta);
	if (past && !allow_stale) {
		snprintf(buf, len, "the flight reaches %s, %.1f h from %s, the nearest valid time of "
			 "the weather data (%s); that is more than weather.max_time_gap_h = %g h, so "
			 "the forecast does not describe it. Fetch a forecast valid nearer the flight, "
			 "or pass --allow-stale (or set weather.allow_stale = yes) to fly it anyway.", ta,
			 a->gap_h, tn, a->file, max_gap_h);
		return -1;
	}
	if (past)
		snprintf(buf, len, "STALE FORECAST: the flight reaches %s, %.1f h from %s, the nearest "
			 "valid time of the weather data (%s); that is more than "
			 "weather.max_time_gap_h = %g h, allowed by --allow-stale or "
			 "weather.allow_stale. Fetch a forecast valid nearer the flight to trust it.",
			 ta, a->gap_h, tn, a->file, max_gap_h);
	else
		snprintf(buf, len, "the weather data hold a single valid time, %s (%s), used as a "
			 "steady field: the flight reaches %s, %.1f h from it (the limit, "
			 "weather.max_time_gap_h, is %g h). Fetch forecast hours that span the flight "
			 "(balloonmc fetch --hours) for winds that change with time.", tn, a->file, ta,
			 a->gap_h, max_gap_h);
	return 1;
}

void
bmc_weather_explain(const bmc_weather *w, double lat, double lon, double z_m, double t,
		    char **cause)
{
	const struct bmc_grid *g = w->grid;
	char cov[256], ts[32];
	int j, i, i1;
	double fy, fx;

	if (!(z_m >= -2000.0 && z_m <= 200000.0)) {
		bmc_cause_set(cause, "the altitude %g m is outside the weather model's range, -2 km to "
			      "200 km.", z_m);
		return;
	}
	if (isfinite(lat) && fabs(lat) >= 90.0 && isfinite(lon)) {
		bmc_cause_set(cause, "the flight reached the %s pole (%g N %g E); a track across the "
			      "pole is not modelled.", lat > 0 ? "north" : "south", lat, lon);
		return;
	}
	if (!(lat >= -90.0 && lat <= 90.0) || !isfinite(lon)) {
		bmc_cause_set(cause, "the point %g N %g E is not a valid position.", lat, lon);
		return;
	}
	if (w->kind != BMC_WK_GRID) {
		bmc_cause_set(cause, "the standard atmosphere could not be evaluated at %g m.", z_m);
		return;
	}
	coverage_text(g, cov, sizeof cov);
	if (bmc_grid_locate(g, lat, lon, &j, &i, &i1, &fy, &fx) != 0) {
		bmc_cause_set(cause, "%s: the point %.4f N %.4f E is outside the weather data, which "
			      "cover %s.", g->first_file, lat, lon, cov);
		return;
	}
	bmc_grib_time_text(t, ts, sizeof ts);
	bmc_cause_set(cause, "%s: the time %s is outside the weather data, which cover %s.",
		      g->first_file, ts, cov);
}
