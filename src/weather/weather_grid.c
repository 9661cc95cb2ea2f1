/* Interpolation in the decoded grid: bilinear in latitude/longitude, linear in geometric height
 * (linear in log pressure), linear in time; the standard atmosphere's shape beyond the levels. */
#include "config.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "weather/atmosphere.h"
#include "base/cause.h"
#include "base/constants.h"
#include "mission/mission.h"
#include "weather/weather_int.h"

/* One column's values at a height. */
struct colv {
	double lnp, t, u, v, w;
	double dudz, dvdz, dtdz;  /* along the column */
	double dudx, dvdx, dudy, dvdy; /* slice only: per unit of the cell fractions fx, fy */
};

/* The standard atmosphere at the sample's height, computed at most once per sample. */
struct stdz {
	int done;
	double z, t, lnp;
};

static void
stdz_get(struct stdz *s)
{
	struct bmc_atm a;

	if (s->done)
		return;
	bmc_atm_standard(s->z, &a);
	s->t = a.temperature_k;
	s->lnp = log(a.pressure_pa);
	s->done = 1;
}

/* bmc_grid_locate, inlined into the sampler. */
static inline __attribute__((always_inline)) int
locate(const struct bmc_grid *g, double lat, double lon, int *j, int *i, int *i1, double *fy,
       double *fx)
{
	double y = (lat - g->lat0) / g->dlat, x, d;
	int jj, ii;

	if (!(y >= -1e-9 && y <= (double)(g->nlat - 1) + 1e-9) || !isfinite(lon))
		return -1;
	if (y < 0.0)
		y = 0.0;
	jj = (int)y;
	if (jj > g->nlat - 2)
		jj = g->nlat - 2;
	*j = jj;
	*fy = y - (double)jj;
	if (*fy > 1.0)
		*fy = 1.0;
	d = lon - g->lon0;
	if (d < -720.0 || d > 720.0)
		d = fmod(d, 360.0);
	while (d < -1e-9)
		d += 360.0;
	while (d >= 360.0)
		d -= 360.0;
	if (d < 0.0)
		d = 0.0;
	if (d >= 360.0 - 1e-9 && !g->global_lon)
		d -= 360.0;
	x = d / g->dlon;
	if (g->global_lon) {
		if (x >= (double)g->nlon)
			x -= (double)g->nlon;
		ii = (int)x;
		if (ii >= g->nlon)
			ii = g->nlon - 1;
		*i = ii;
		*fx = x - (double)ii;
		*i1 = ii + 1 == g->nlon ? 0 : ii + 1;
		return 0;
	}
	if (x < -1e-9 || x > (double)(g->nlon - 1) + 1e-9)
		return -1;
	if (x < 0.0)
		x = 0.0;
	ii = (int)x;
	if (ii > g->nlon - 2)
		ii = g->nlon - 2;
	*i = ii;
	*fx = x - (double)ii;
	if (*fx > 1.0)
		*fx = 1.0;
	*i1 = ii + 1;
	return 0;
}

int
bmc_grid_locate(const struct bmc_grid *g, double lat, double lon, int *j, int *i, int *i1,
		double *fy, double *fx)
{
	return locate(g, lat, lon, j, i, i1, fy, fx);
}

/* The column at one node interpolated to height z; *kg is the level guess (updated). du/dv are the
 * node's perturbations per level or NULL; ground is the node's ground height. */
static void
column(const struct bmc_grid *g, const float *blk, const float *ext, double z, int *kg,
       const float *du, const float *dv, double ground, struct stdz *sz, struct colv *o)
{
	const int n = g->nlev;
	const float *top = blk + (size_t)(n - 1) * BMC_GF_N, *l0, *l1;
	int k = *kg;
	double f, a;

	if (z >= top[BMC_GF_Z]) {
		/* Above the top: T and ln P follow the standard atmosphere's shape from the top
		 * level; the wind is held at its top value. */
		stdz_get(sz);
		o->t = top[BMC_GF_T] + (sz->t - ext[2]);
		o->lnp = g->lnp[n - 1] + (sz->lnp - ext[3]);
		o->u = top[BMC_GF_U] + (du ? du[n - 1] : 0.0f);
		o->v = top[BMC_GF_V] + (dv ? dv[n - 1] : 0.0f);
		o->w = top[BMC_GF_W];
		o->dudz = o->dvdz = o->dtdz = 0.0;
		*kg = n - 2;
		return;
	}
	if (z < blk[BMC_GF_Z] - 0.01) {
		/* Below the lowest level (by more than the float rounding of its height): the same
		 * for T and P; the wind decreases linearly to 0 at the ground. */
		stdz_get(sz);
		o->t = blk[BMC_GF_T] + (sz->t - ext[0]);
		o->lnp = g->lnp[0] + (sz->lnp - ext[1]);
		/* Where the lowest level lies under the node's ground (extrapolated under a
		 * mountain) its wind is held below it: the column stays continuous there. */
		a = blk[BMC_GF_Z] > ground ? (z - ground) / (blk[BMC_GF_Z] - ground) : 1.0;
		if (a < 0.0)
			a = 0.0;
		o->u = a * (blk[BMC_GF_U] + (du ? du[0] : 0.0f));
		o->v = a * (blk[BMC_GF_V] + (dv ? dv[0] : 0.0f));
		o->w = a * blk[BMC_GF_W];
		if (a > 0.0 && blk[BMC_GF_Z] > ground) {
			o->dudz = (blk[BMC_GF_U] + (du ? du[0] : 0.0f)) / (blk[BMC_GF_Z] - ground);
			o->dvdz = (blk[BMC_GF_V] + (dv ? dv[0] : 0.0f)) / (blk[BMC_GF_Z] - ground);
		} else {
			o->dudz = o->dvdz = 0.0;
		}
		o->dtdz = -0.0065; /* the standard troposphere's lapse rate, as the extension */
		*kg = 0;
		return;
	}
	/* The largest k with z_k <= z, at most n - 2: unique, whatever the guess. */
	if (k < 0 || k > n - 2)
		k = 0;
	while (k > 0 && BMC_GF(blk, BMC_GF_Z, k) > z)
		k--;
	while (k < n - 2 && BMC_GF(blk, BMC_GF_Z, k + 1) <= z)
		k++;
	*kg = k;
	l0 = blk + (size_t)k * BMC_GF_N;
	l1 = l0 + BMC_GF_N;
	a = 1.0 / (l1[BMC_GF_Z] - l0[BMC_GF_Z]);
	f = (z - l0[BMC_GF_Z]) * a;
	o->lnp = g->lnp[k] + f * (g->lnp[k + 1] - g->lnp[k]);
	o->t = l0[BMC_GF_T] + f * (l1[BMC_GF_T] - l0[BMC_GF_T]);
	o->u = l0[BMC_GF_U] + f * (l1[BMC_GF_U] - l0[BMC_GF_U]);
	o->v = l0[BMC_GF_V] + f * (l1[BMC_GF_V] - l0[BMC_GF_V]);
	o->w = l0[BMC_GF_W] + f * (l1[BMC_GF_W] - l0[BMC_GF_W]);
	o->dudz = (l1[BMC_GF_U] - l0[BMC_GF_U]) * a;
	o->dvdz = (l1[BMC_GF_V] - l0[BMC_GF_V]) * a;
	o->dtdz = (l1[BMC_GF_T] - l0[BMC_GF_T]) * a;
	if (du != NULL) {
		o->u += du[k] + f * (du[k + 1] - du[k]);
		o->v += dv[k] + f * (dv[k + 1] - dv[k]);
		o->dudz += (du[k + 1] - du[k]) * a;
		o->dvdz += (dv[k + 1] - dv[k]) * a;
	}
}

/* The perturbation table of node (j, i), or NULL outside the box. */
static const float *
pert_node(const struct bmc_grid *g, const struct bmc_wind_pert *p, int j, int i, const float *t)
{
	int jj = j - p->j0, ii = i - p->i0;

	if (jj < 0 || jj >= p->nj)
		return NULL;
	if (ii < 0 && g->global_lon)
		ii += g->nlon;
	if (ii < 0 || ii >= p->ni)
		return NULL;
	return t + ((size_t)jj * p->ni + ii) * p->nk;
}

/* The four corners at one time and member, combined bilinearly. */
static void
slice(const struct bmc_grid *g, const struct bmc_wind_pert *p, int it, int im, int j, int i,
      int i1, double fy, double fx, double z, int *kg, struct stdz *sz, struct colv *o)
{
	const size_t nb = (size_t)BMC_GF_N * g->nlev;
	const size_t base = ((size_t)it * g->nmem + im) * g->nlat;
	const int jj[4] = { j, j, j + 1, j + 1 }, ii[4] = { i, i1, i, i1 };
	const double wgt[4] = { (1 - fy) * (1 - fx), (1 - fy) * fx, fy * (1 - fx), fy * fx };
	/* the weights' derivatives in fx and fy, for the horizontal gradients */
	const double gx[4] = { -(1 - fy), 1 - fy, -fy, fy }, gy[4] = { -(1 - fx), -fx, 1 - fx, fx };
	int c, k0 = *kg, k, first = 1;
	struct colv cv;

	o->lnp = o->t = o->u = o->v = o->w = 0.0;
	o->dudz = o->dvdz = o->dtdz = o->dudx = o->dvdx = o->dudy = o->dvdy = 0.0;
	for (c = 0; c < 4; c++) {
		size_t node = (base + jj[c]) * g->nlon + ii[c];
		const float *du = NULL, *dv = NULL;
		double ground = g->orog ? g->orog[(size_t)jj[c] * g->nlon + ii[c]] : 0.0;

		if (p != NULL && p->on_grid && p->drawn) {
			du = pert_node(g, p, jj[c], ii[c], p->du);
			dv = du ? p->dv + (du - p->du) : NULL; /* the same layout */
		}
		k = k0;
		column(g, g->col + node * nb, g->ext + node * 4, z, &k, du, dv, ground, sz, &cv);
		if (first)
			*kg = k;
		first = 0;
		o->lnp += wgt[c] * cv.lnp;
		o->t += wgt[c] * cv.t;
		o->u += wgt[c] * cv.u;
		o->v += wgt[c] * cv.v;
		o->w += wgt[c] * cv.w;
		o->dudz += wgt[c] * cv.dudz;
		o->dvdz += wgt[c] * cv.dvdz;
		o->dtdz += wgt[c] * cv.dtdz;
		o->dudx += gx[c] * cv.u;
		o->dvdx += gx[c] * cv.v;
		o->dudy += gy[c] * cv.u;
		o->dvdy += gy[c] * cv.v;
	}
}

/* The cell cache (struct bmc_wx_cell): per corner c (0: j, i; 1: j, i1; 2: j + 1, i; 3: j + 1, i1)
 * a column is linear in z between its bracketing levels, v_c(z) = A_c + B_c z (A_c the line's
 * value at z = 0: a few hundred m/s at most, so rounding costs ~1e-13 of it); the bilinear
 * combination sum_c w_c(fx, fy) v_c is kept as A = a0 + a1 fx + a2 fy + a3 fx fy (and B alike),
 * c[s][0..7][field] = a0, a1, a2, a3, b0, b1, b2, b3. */
enum { CF_U, CF_V, CF_LNP, CF_T, CF_W, CF_N };

/* The column of corner c of the cell's slice s. */
static const float *
cell_column(const struct bmc_grid *g, const struct bmc_wx_cell *cl, int s, int c)
{
	const size_t base = ((size_t)(cl->it + s) * g->nmem + cl->im) * g->nlat;
	const int jj = cl->j + (c >> 1), ii = c & 1 ? cl->i1 : cl->i;

	return g->col + ((base + jj) * g->nlon + ii) * ((size_t)BMC_GF_N * g->nlev);
}

/* Brackets z in corner c of slice s (its bracket the guess) and fits its line; -1 when z is outside
 * the column's levels (column()'s extensions are not linear in z). */
static int
cell_corner(const struct bmc_grid *g, const struct bmc_wind_pert *p, struct bmc_wx_cell *cl,
	    int s, int c, double z)
{
	const int n = g->nlev;
	const float *b = cell_column(g, cl, s, c), *l0, *l1, *du = NULL, *dv = NULL;
	double (*ab)[BMC_WX_CELL_FIELDS] = cl->ab[s][c], v0[CF_N], v1[CF_N], a;
	int k = cl->k[s][c], f;

	/* column()'s interior: z_0 - 0.01 <= z < z_top */
	if (!(z >= b[BMC_GF_Z] - 0.01 && z < BMC_GF(b, BMC_GF_Z, n - 1)))
		return -1;
	if (k < 0 || k > n - 2)
		k = 0;
	while (k > 0 && BMC_GF(b, BMC_GF_Z, k) > z)
		k--;
	while (k < n - 2 && BMC_GF(b, BMC_GF_Z, k + 1) <= z)
		k++;
	cl->k[s][c] = k;
	cl->lo[s][c] = k == 0 ? b[BMC_GF_Z] - 0.01 : BMC_GF(b, BMC_GF_Z, k);
	cl->hi[s][c] = BMC_GF(b, BMC_GF_Z, k + 1);
	l0 = b + (size_t)k * BMC_GF_N;
	l1 = l0 + BMC_GF_N;
	if (p != NULL && p->on_grid && p->drawn) {
		du = pert_node(g, p, cl->j + (c >> 1), c & 1 ? cl->i1 : cl->i, p->du);
		dv = du ? p->dv + (du - p->du) : NULL;
	}
	v0[CF_LNP] = g->lnp[k];
	v1[CF_LNP] = g->lnp[k + 1];
	v0[CF_T] = l0[BMC_GF_T];
	v1[CF_T] = l1[BMC_GF_T];
	v0[CF_U] = l0[BMC_GF_U];
	v1[CF_U] = l1[BMC_GF_U];
	v0[CF_V] = l0[BMC_GF_V];
	v1[CF_V] = l1[BMC_GF_V];
	v0[CF_W] = l0[BMC_GF_W];
	v1[CF_W] = l1[BMC_GF_W];
	if (du != NULL) {
		v0[CF_U] += du[k];
		v1[CF_U] += du[k + 1];
		v0[CF_V] += dv[k];
		v1[CF_V] += dv[k + 1];
	}
	a = 1.0 / ((double)l1[BMC_GF_Z] - l0[BMC_GF_Z]);
	for (f = 0; f < CF_N; f++) {
		ab[1][f] = (v1[f] - v0[f]) * a;
		ab[0][f] = v0[f] - (double)l0[BMC_GF_Z] * ab[1][f];
	}
	ab[0][CF_N] = ab[1][CF_N] = 0.0;
	return 0;
}

/* The bilinear combination of slice s's corners. */
static void
cell_combine(struct bmc_wx_cell *cl, int s)
{
	double (*q)[BMC_WX_CELL_FIELDS] = cl->c[s];
	int f, h;

	for (h = 0; h < 2; h++) {
		const double *v0 = cl->ab[s][0][h], *v1 = cl->ab[s][1][h], *v2 = cl->ab[s][2][h],
			     *v3 = cl->ab[s][3][h];

		for (f = 0; f < BMC_WX_CELL_FIELDS; f++) {
			q[4 * h][f] = v0[f];
			q[4 * h + 1][f] = v1[f] - v0[f];
			q[4 * h + 2][f] = v2[f] - v0[f];
			q[4 * h + 3][f] = v3[f] - v2[f] - v1[f] + v0[f];
		}
	}
}

/* The band of heights where every corner keeps its bracket. */
static void
cell_band(struct bmc_wx_cell *cl)
{
	double zlo = -INFINITY, zhi = INFINITY;
	int s, c;

	for (s = 0; s < cl->ns; s++)
		for (c = 0; c < 4; c++) {
			if (cl->lo[s][c] > zlo)
				zlo = cl->lo[s][c];
			if (cl->hi[s][c] < zhi)
				zhi = cl->hi[s][c];
		}
	cl->zlo = zlo;
	cl->zhi = zhi;
}

/* Brings the cell (its key set) to height z: refits the corners whose bracket z left (all with
 * all = 1); -1 (and the cell marked invalid) when a corner's column is outside its levels. */
static int
cell_update(const struct bmc_grid *g, const struct bmc_wind_pert *p, struct bmc_wx_cell *cl,
	    double z, int all)
{
	int s, c, changed;

	for (s = 0; s < cl->ns; s++) {
		changed = 0;
		for (c = 0; c < 4; c++) {
			if (!all && z >= cl->lo[s][c] && z < cl->hi[s][c])
				continue;
			if (cell_corner(g, p, cl, s, c, z) != 0) {
				cl->ok = 0;
				return -1;
			}
			changed = 1;
		}
		if (changed)
			cell_combine(cl, s);
	}
	cell_band(cl);
	cl->ok = 1;
	return 0;
}

/* One slice of the cell at (fx, fy, z): what slice() gives, from the coefficients (the first loop
 * runs over the fields side by side). */
static inline __attribute__((always_inline)) void
cell_eval(const struct bmc_wx_cell *cl, int s, double fx, double fy, double z, struct colv *o)
{
	const double (*q)[BMC_WX_CELL_FIELDS] = cl->c[s];
	const double dz = z;
	double val[BMC_WX_CELL_FIELDS], dvz[BMC_WX_CELL_FIELDS], ddx[2], ddy[2];
	int f;

	for (f = 0; f < BMC_WX_CELL_FIELDS; f++) {
		double b = q[4][f] + fx * q[5][f] + fy * (q[6][f] + fx * q[7][f]);

		dvz[f] = b;
		val[f] = q[0][f] + fx * q[1][f] + fy * (q[2][f] + fx * q[3][f]) + dz * b;
	}
	/* the horizontal derivatives of u and v only */
	for (f = CF_U; f <= CF_V; f++) {
		ddx[f] = q[1][f] + fy * q[3][f] + dz * (q[5][f] + fy * q[7][f]);
		ddy[f] = q[2][f] + fx * q[3][f] + dz * (q[6][f] + fx * q[7][f]);
	}
	o->lnp = val[CF_LNP];
	o->t = val[CF_T];
	o->u = val[CF_U];
	o->v = val[CF_V];
	o->w = val[CF_W];
	o->dudz = dvz[CF_U];
	o->dvdz = dvz[CF_V];
	o->dtdz = dvz[CF_T];
	o->dudx = ddx[CF_U];
	o->dvdx = ddx[CF_V];
	o->dudy = ddy[CF_U];
	o->dvdy = ddy[CF_V];
}

int
bmc_grid_sample(const struct bmc_grid *g, const struct bmc_wind_pert *p, struct bmc_wx_cursor *cur,
		double lat, double lon, double z_m, double t, struct bmc_wx *out)
{
	struct bmc_wx_cursor local;
	struct stdz sz = { 0 };
	struct colv a, b;
	struct bmc_wx_cell *cl;
	int j, i, i1, it = 0, im, kg, ns, cached = 0;
	uint64_t serial;
	double fy, fx, wt = 0.0, dudt = 0.0, dvdt = 0.0;

	if (cur == NULL) {
		memset(&local, 0, sizeof local);
		cur = &local;
	}
	if (!(z_m >= -2000.0 && z_m <= 200000.0) || !isfinite(t))
		return BMC_EFAIL;
	if (locate(g, lat, lon, &j, &i, &i1, &fy, &fx) != 0)
		return BMC_EFAIL;
	if (g->ntime > 1) {
		if (t < g->times[0] || t > g->times[g->ntime - 1])
			return BMC_EFAIL;
		it = cur->valid ? cur->itime : 0;
		if (it < 0 || it > g->ntime - 2)
			it = 0;
		while (it > 0 && g->times[it] > t)
			it--;
		while (it < g->ntime - 2 && g->times[it + 1] <= t)
			it++;
		wt = (t - g->times[it]) / (g->times[it + 1] - g->times[it]);
	}
	im = p != NULL && p->mode == BMC_WIND_ENSEMBLE && p->drawn ? p->member : cur->member;
	if (im < 0 || im >= g->nmem)
		im = 0;
	sz.z = z_m;
	kg = cur->valid ? cur->ilev_lo : 0;
	ns = g->ntime > 1 ? 2 : 1;
	serial = p != NULL && p->on_grid && p->drawn ? p->serial : 0;
	cl = &cur->cell;
	if (cl->ok && cl->j == j && cl->i == i && cl->it == it && cl->im == im && cl->grid == g &&
	    cl->pert_serial == serial) {
		/* the same cell: only the corners whose bracket z left are fitted again */
		cached = (z_m >= cl->zlo && z_m < cl->zhi) || cell_update(g, p, cl, z_m, 0) == 0;
	} else {
		cl->j = j;
		cl->i = i;
		cl->i1 = i1;
		cl->it = it;
		cl->im = im;
		cl->ns = ns;
		cl->grid = g;
		cl->pert_serial = serial;
		for (int s = 0; s < 2; s++)
			for (int c = 0; c < 4; c++)
				cl->k[s][c] = kg;
		cached = cell_update(g, p, cl, z_m, 1) == 0;
	}
	if (cached)
		kg = cl->k[0][0];
	if (cached)
		cell_eval(cl, 0, fx, fy, z_m, &a);
	else
		slice(g, p, it, im, j, i, i1, fy, fx, z_m, &kg, &sz, &a);
	if (g->ntime > 1) {
		/* the next time too (also at wt = 0, for the time tendency) */
		if (cached)
			cell_eval(cl, 1, fx, fy, z_m, &b);
		else
			slice(g, p, it + 1, im, j, i, i1, fy, fx, z_m, &kg, &sz, &b);
		dudt = (b.u - a.u) / (g->times[it + 1] - g->times[it]);
		dvdt = (b.v - a.v) / (g->times[it + 1] - g->times[it]);
		a.lnp += wt * (b.lnp - a.lnp);
		a.t += wt * (b.t - a.t);
		a.u += wt * (b.u - a.u);
		a.v += wt * (b.v - a.v);
		a.w += wt * (b.w - a.w);
		a.dudz += wt * (b.dudz - a.dudz);
		a.dvdz += wt * (b.dvdz - a.dvdz);
		a.dtdz += wt * (b.dtdz - a.dtdz);
		a.dudx += wt * (b.dudx - a.dudx);
		a.dvdx += wt * (b.dvdx - a.dvdx);
		a.dudy += wt * (b.dudy - a.dudy);
		a.dvdy += wt * (b.dvdy - a.dvdy);
	}
	out->du_dlat = a.dudy / g->dlat;
	out->dv_dlat = a.dvdy / g->dlat;
	out->du_dlon = a.dudx / g->dlon;
	out->dv_dlon = a.dvdx / g->dlon;
	if (p != NULL && !p->on_grid && p->drawn && p->mode != BMC_WIND_ENSEMBLE) {
		double du, dv, grad[6];

		bmc_wind_pert_eval_grad(p, lat, lon, z_m, t, &du, &dv, grad);
		a.u += du;
		a.v += dv;
		a.dudz += grad[0];
		a.dvdz += grad[1];
		out->du_dlat += grad[2];
		out->dv_dlat += grad[3];
		out->du_dlon += grad[4];
		out->dv_dlon += grad[5];
	}
	out->du_dz = a.dudz;
	out->dv_dz = a.dvdz;
	out->du_dt = dudt;
	out->dv_dt = dvdt;
	out->dtemp_dz = a.dtdz;
	cur->ilat = j;
	cur->ilon = i;
	cur->itime = it;
	cur->ilev_lo = kg;
	cur->ilev_hi = kg + 1;
	cur->valid = 1;
	out->u_ms = a.u;
	out->v_ms = a.v;
	out->w_ms = a.w;
	out->temperature_k = a.t;
	out->pressure_pa = exp(a.lnp);
	out->density_kgm3 = out->pressure_pa / (BMC_R_AIR * a.t);
	return BMC_OK;
}

int
bmc_grid_ground(const struct bmc_grid *g, double lat, double lon, double *ground_m, double *land)
{
	int j, i, i1;
	double fy, fx;
	size_t r0, r1;

	if (bmc_grid_locate(g, lat, lon, &j, &i, &i1, &fy, &fx) != 0)
		return BMC_EFAIL;
	r0 = (size_t)j * g->nlon;
	r1 = r0 + g->nlon;
#define BILIN(a) ((1 - fy) * ((1 - fx) * (a)[r0 + i] + fx * (a)[r0 + i1]) + \
		  fy * ((1 - fx) * (a)[r1 + i] + fx * (a)[r1 + i1]))
	*ground_m = g->orog ? BILIN(g->orog) : 0.0;
	*land = g->lsm ? BILIN(g->lsm) : -1.0;
#undef BILIN
	if (*land > 1.0)
		*land = 1.0;
	return BMC_OK;
}
