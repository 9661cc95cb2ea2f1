/* Private to the weather module (weather.c, weather_grid.c, wind_perturb.c, grib.c): the decoded
 * grid, the weather object and the perturbation workspace. Nothing outside these files uses it. */
#ifndef BMC_GRIB_H
#define BMC_GRIB_H

#include <stddef.h>
#include <stdint.h>

#include "weather/weather.h"

/* Per node, per valid time and member, a block of nlev records of BMC_GF_N floats (z, t, u, v, w
 * of one level side by side: the two levels around a height share a cache line or two). */
enum bmc_grid_field { BMC_GF_Z, BMC_GF_T, BMC_GF_U, BMC_GF_V, BMC_GF_W, BMC_GF_N };
#define BMC_GF(blk, f, k) ((blk)[(size_t)(k) * BMC_GF_N + (f)])

/* A regular lat/lon grid decoded into floats, rows south to north, columns west to east,
 * levels from the highest pressure (lowest height) up. */
struct bmc_grid {
	int nlat, nlon, nlev, ntime, nmem;
	double lat0, dlat;       /* latitude of row 0 and the (positive) row step */
	double lon0, dlon;       /* longitude of column 0 (the data's convention) and the column step */
	int global_lon;          /* nlon * dlon == 360: columns wrap */
	double *lev_pa;          /* nlev pressures, decreasing */
	double *lnp;             /* log(lev_pa) */
	double *times;           /* ntime valid times (s since the epoch), increasing */
	int *members;            /* nmem perturbation numbers, increasing */
	float *col;              /* [time][member][lat][lon][level][field] */
	/* Per [time][member][lat][lon]: the standard atmosphere at the lowest and the top level's
	 * height, for the extensions: t_bot, lnp_bot, t_top, lnp_top. */
	float *ext;
	float *orog;             /* [lat][lon] metres, or NULL */
	double orog_max;         /* its highest node (0 without it) */
	float *lsm;              /* [lat][lon] 0..1, or NULL */
	int has_w;
	char first_file[256];    /* for messages */
	int nfiles;
	struct bmc_wx_file *files; /* nfiles descriptions */
	int *time_file;          /* ntime: the file each valid time came from */
	/* [time][member][level][field]: the file a column field came from (for messages) */
	int *src_file;
};

enum bmc_weather_kind { BMC_WK_STANDARD, BMC_WK_UNIFORM, BMC_WK_GRID };

struct bmc_weather {
	int kind;
	double wind_east_ms, wind_north_ms;
	struct bmc_grid *grid;   /* BMC_WK_GRID only */
	char *notes;             /* implausible data let through (weather.plausibility = warn) */
};

/* A lattice of perturbation nodes: lat/lon regular, heights either per grid node (paper mode on a
 * grid: the table is indexed like the grid's nodes inside the box) or fixed (synthetic lattices). */
struct bmc_wind_pert {
	int mode;                /* enum bmc_wind_mode */
	int on_grid;             /* paper mode on gridded data: du/dv are added to the node columns */
	int drawn;
	/* The box in node indices (on_grid) or the synthetic lattice. */
	int j0, i0, nj, ni, nk;  /* on_grid: rows j0..j0+nj-1, columns i0.. (mod nlon), nk = nlev */
	double lat0, dlat, lon0, dlon; /* synthetic lattice */
	double *zk;              /* synthetic lattice: nk heights (m), increasing */
	double *maxu, *maxv;     /* paper: per level, max |u| and |v| over the box */
	float *du, *dv;          /* [j][i][k] */
	/* correlated: the field's parameters */
	double sd_ms, length_km, height_m, fraction;
	/* calibrated: nt time slices of nj*ni*nk (t0 + it*dt), the time correlation (s), the
	 * forecast's cycle (the lead time is t - t_cycle) and the sd of each lattice level at the
	 * table's lead times, [k][l] */
	int nt;
	double t0, dt, time_s, t_cycle;
#define BMC_PERT_MAX_LEAD 8
	int nlead;
	double lead_h[BMC_PERT_MAX_LEAD];
	double *sdk;
	double box[4];
	uint64_t serial;         /* a number no other draw of any table has had (0: none drawn) */
	/* ensemble */
	int member;              /* the index of the weather member drawn */
	int nmem;
};

/* Reads the files into a grid; fills cause with a sentence naming the file on failure. */
int bmc_grib_load(const char *const *files, int nfiles, struct bmc_grid **out, char **cause);
/* Checks a decoded grid against physical bounds (plausible.c): temperature, wind speed, heights
 * increasing upward and near the standard atmosphere's, hydrostatic thickness. Returns BMC_OK,
 * or BMC_EINPUT with a sentence naming the file, field, level, valid time and grid point of the
 * first violation (and how many values violate); *hard = 1 when the grid cannot be sampled at
 * all (heights not increasing upward), whatever weather.plausibility says. */
int bmc_grid_check_plausible(const struct bmc_grid *g, int *hard, char **cause);
void bmc_grid_free(struct bmc_grid *g);
/* Writes a time as YYYY-MM-DDTHH:MMZ. */
void bmc_grib_time_text(double t, char *buf, size_t len);

/* Grid sampling (weather_grid.c). */
int bmc_grid_sample(const struct bmc_grid *g, const struct bmc_wind_pert *p,
		    struct bmc_wx_cursor *cur, double lat, double lon, double z_m, double t,
		    struct bmc_wx *out);
/* Horizontal position in the grid: row/column and fractions; 0, or -1 outside. */
int bmc_grid_locate(const struct bmc_grid *g, double lat, double lon, int *j, int *i, int *i1,
		    double *fy, double *fx);
int bmc_grid_ground(const struct bmc_grid *g, double lat, double lon, double *ground_m,
		    double *land);
/* The perturbation of a synthetic lattice at a point and time (added to u, v). */
void bmc_wind_pert_eval(const struct bmc_wind_pert *p, double lat, double lon, double z_m,
			double t, double *du, double *dv);
/* The same with the gradients of the interpolation (grad may be NULL): du/dz, dv/dz (1/s),
 * du/dlat, dv/dlat, du/dlon, dv/dlon (m/s per degree); 0 where the field is held constant. */
void bmc_wind_pert_eval_grad(const struct bmc_wind_pert *p, double lat, double lon, double z_m,
			     double t, double *du, double *dv, double *grad);

#endif
