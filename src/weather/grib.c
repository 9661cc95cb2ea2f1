/* The GRIB reader: eccodes, one thread, every message decoded once into the float blocks of
 * struct bmc_grid (see weather_int.h). */
#include "config.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <eccodes.h>

#include "weather/atmosphere.h"
#include "base/cause.h"
#include "base/timeutil.h"
#include "base/constants.h"
#include "weather/weather_int.h"

/* The fields we read; the first BMC_GF_N are the column fields. */
enum { RF_GH, RF_T, RF_U, RF_V, RF_W, RF_OROG, RF_LSM, RF_N };
static const char *const field_names[RF_N] = { "gh", "t", "u", "v", "w", "orog", "lsm" };

/* The grid of a message, to compare messages. */
struct gsig {
	long ni, nj;
	double lat_first, lat_last, lon_first, lon_last;
	long ineg, jpos, jcons;
};

struct rec {
	int field;
	double pa;               /* 0 for surface fields */
	double time;
	long member;
	int file;
	float *data;             /* normalised: rows south to north, columns west to east */
};

struct loader {
	const char *const *files;
	int nfiles;
	struct rec *recs;
	int nrecs, caprecs;
	int have_sig;
	struct gsig sig;
	int sig_file;
	double *buf;
	size_t bufcap;
	unsigned char *msg;   /* a padded copy of the message being decoded */
	size_t msgcap;
	struct bmc_wx_file *info; /* nfiles descriptions, filled as messages are read */
};

static void
quiet_log(const codes_context *c, int level, const char *mesg)
{
	(void)c;
	(void)level;
	(void)mesg;
}

/* Seconds since the epoch of a GRIB date (YYYYMMDD) and time (HHMM), UTC. */
static double
civil_seconds(long ymd, long hhmm)
{
	return bmc_time_from_utc((int)(ymd / 10000), (int)(ymd / 100 % 100), (int)(ymd % 100),
				 (int)(hhmm / 100), (int)(hhmm % 100), 0.0);
}

void
bmc_grib_time_text(double t, char *buf, size_t len)
{
	bmc_time_format(t, 0, buf, len);
}

static void
level_text(double pa, char *buf, size_t len)
{
	if (pa >= 100.0)
		snprintf(buf, len, "%g hPa", pa / 100.0);
	else
		snprintf(buf, len, "%g Pa", pa);
}

static int
get_str(codes_handle *h, const char *key, char *buf, size_t len)
{
	size_t n = len;

	buf[0] = '\0';
	if (codes_get_string(h, key, buf, &n) != 0) {
		buf[0] = '\0';
		return -1;
	}
	return 0;
}

static long
get_long(codes_handle *h, const char *key, long dflt)
{
	long v;

	return codes_get_long(h, key, &v) == 0 ? v : dflt;
}

static double
get_double(codes_handle *h, const char *key, double dflt)
{
	double v;

	return codes_get_double(h, key, &v) == 0 ? v : dflt;
}

/* The pressure (Pa) of an isobaric message, or 0 when the message is not on a pressure level. */
static double
message_pressure(codes_handle *h, const char *tol)
{
	long type = get_long(h, "typeOfFirstFixedSurface", -1);
	long sv, sf;

	if (strcmp(tol, "isobaricInhPa") != 0 && strcmp(tol, "isobaricInPa") != 0)
		return 0.0;
	if (type == 100 && codes_get_long(h, "scaledValueOfFirstFixedSurface", &sv) == 0 &&
	    codes_get_long(h, "scaleFactorOfFirstFixedSurface", &sf) == 0 && sf >= -10 && sf <= 10)
		return (double)sv * pow(10.0, (double)-sf);
	if (strcmp(tol, "isobaricInhPa") == 0)
		return get_double(h, "level", 0.0) * 100.0;
	return get_double(h, "level", 0.0);
}

static void
sig_text(const struct gsig *s, char *buf, size_t len)
{
	snprintf(buf, len, "%ld x %ld points from %g N %g E to %g N %g E", s->ni, s->nj, s->lat_first,
		 s->lon_first, s->lat_last, s->lon_last);
}

static int
sig_equal(const struct gsig *a, const struct gsig *b)
{
	return a->ni == b->ni && a->nj == b->nj && fabs(a->lat_first - b->lat_first) < 1e-6 &&
	       fabs(a->lat_last - b->lat_last) < 1e-6 && fabs(a->lon_first - b->lon_first) < 1e-6 &&
	       fabs(a->lon_last - b->lon_last) < 1e-6 && a->ineg == b->ineg && a->jpos == b->jpos &&
	       a->jcons == b->jcons;
}

static int
add_rec(struct loader *L, const struct rec *r)
{
	struct rec *n;

	if (L->nrecs == L->caprecs) {
		int cap = L->caprecs ? 2 * L->caprecs : 256;

		if ((n = realloc(L->recs, (size_t)cap * sizeof *n)) == NULL)
			return BMC_ENOMEM;
		L->recs = n;
		L->caprecs = cap;
	}
	L->recs[L->nrecs++] = *r;
	return BMC_OK;
}

/* Adds what one message says about its file: model, cycle, valid time, grid. */
static void
note_file(struct loader *L, codes_handle *h, int fi, const struct gsig *s, double valid)
{
	struct bmc_wx_file *d = &L->info[fi];
	char centre[32];
	long proc = get_long(h, "generatingProcessIdentifier", -1);
	long pert = get_long(h, "perturbationNumber", -1);
	double cycle = civil_seconds(get_long(h, "dataDate", 19700101), get_long(h, "dataTime", 0));
	double span;
	int k;

	if (d->messages++ == 0) {
		snprintf(d->path, sizeof d->path, "%s", L->files[fi]);
		get_str(h, "centre", centre, sizeof centre);
		if (strcmp(centre, "kwbc") == 0 && pert >= 0)
			snprintf(d->model, sizeof d->model, "GEFS (NCEP)");
		else if (strcmp(centre, "kwbc") == 0 && (proc == 81 || proc == 96))
			snprintf(d->model, sizeof d->model, "GFS (NCEP)");
		else
			snprintf(d->model, sizeof d->model, "centre %s, process %ld",
				 centre[0] ? centre : "unknown", proc);
		d->cycle = cycle;
		span = s->ineg ? s->lon_first - s->lon_last : s->lon_last - s->lon_first;
		while (span < 0.0)
			span += 360.0;
		snprintf(d->grid, sizeof d->grid, "regular_ll %ld x %ld, %g x %g deg, %g to %g N, "
			 "%g to %g E", s->ni, s->nj, span / (double)(s->ni - 1),
			 fabs(s->lat_last - s->lat_first) / (double)(s->nj - 1),
			 fmin(s->lat_first, s->lat_last), fmax(s->lat_first, s->lat_last),
			 s->ineg ? s->lon_last : s->lon_first, s->ineg ? s->lon_first : s->lon_last);
	} else if (d->cycle != cycle) {
		d->cycle = NAN;
	}
	for (k = 0; k < d->ntimes && k < BMC_WX_FILE_TIMES; k++)
		if (d->valid[k] == valid)
			return;
	if (d->ntimes < BMC_WX_FILE_TIMES) {
		d->valid[d->ntimes] = valid;
		d->hours[d->ntimes] = (valid - cycle) / 3600.0;
	}
	d->ntimes++;
}

/* Reads one message of a field we use into a record; returns BMC_OK, or an error with cause. */
/* eccodes aborts on some corrupt packings, and its decoders can fault on others (its own tools
 * crash on them too): the assertion hook and a fault handler, set only while one message's values
 * are decoded, jump back to the loader, which refuses the file. */
static __thread sigjmp_buf *assert_jump;
static __thread char assert_text[256];

static void
on_codes_assertion(const char *message)
{
	if (assert_jump != NULL) {
		snprintf(assert_text, sizeof assert_text, "%s", message);
		siglongjmp(*assert_jump, 1);
	}
	abort();
}

static void
on_decode_fault(int sig)
{
	static const char text[] = "the eccodes decoder faulted on its data";

	if (assert_jump != NULL) {
		memcpy(assert_text, text, sizeof text);
		siglongjmp(*assert_jump, 2);
	}
	signal(sig, SIG_DFL);
	raise(sig);
}

/* Bytes of zeros after the copy of a message: eccodes's decoders of some packings read past the
 * end of a corrupt message before they notice. */
#define MESSAGE_PAD 65536

/* Decodes the values of h from a zero-padded copy of its message, with eccodes's assertions and
 * faults turned into an error. */
static int
guarded_get_values(struct loader *L, codes_handle *h, double *buf, size_t *k)
{
	codes_handle *volatile copy = NULL;
	struct sigaction sa, old_segv, old_bus;
	const void *msg;
	size_t len;
	sigjmp_buf jb;
	int rc, jumped;

	assert_text[0] = '\0';
	if (codes_get_message(h, &msg, &len) != 0)
		return -1;
	if (len + MESSAGE_PAD > L->msgcap) {
		unsigned char *nb = realloc(L->msg, len + MESSAGE_PAD);

		if (nb == NULL)
			return -1;
		L->msg = nb;
		L->msgcap = len + MESSAGE_PAD;
	}
	memcpy(L->msg, msg, len);
	memset(L->msg + len, 0, MESSAGE_PAD);
	if ((copy = codes_handle_new_from_message(NULL, L->msg, len)) == NULL)
		return -1;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_decode_fault;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGSEGV, &sa, &old_segv);
	sigaction(SIGBUS, &sa, &old_bus);
	if ((jumped = sigsetjmp(jb, 1)) != 0) {
		assert_jump = NULL;
		sigaction(SIGSEGV, &old_segv, NULL);
		sigaction(SIGBUS, &old_bus, NULL);
		/* After a fault the handle's state is unknown: it is left, not freed. */
		if (jumped == 1)
			codes_handle_delete(copy);
		return -1;
	}
	assert_jump = &jb;
	rc = codes_get_double_array(copy, "values", buf, k);
	assert_jump = NULL;
	sigaction(SIGSEGV, &old_segv, NULL);
	sigaction(SIGBUS, &old_bus, NULL);
	codes_handle_delete(copy);
	return rc;
}

static int
read_message(struct loader *L, codes_handle *h, int fi, int msgno, int field, double pa,
	     double divisor, char **cause)
{
	const char *file = L->files[fi];
	char gt[64], lev[32], a[160], b[160];
	struct gsig s;
	struct rec r;
	size_t n, k;
	long jr, ic;
	double missing;
	long nmiss;

	level_text(pa, lev, sizeof lev);
	if (get_str(h, "gridType", gt, sizeof gt) != 0 || strcmp(gt, "regular_ll") != 0) {
		bmc_cause_set(cause, "%s: message %d (%s%s%s) is on a grid of type '%s'; only regular "
			      "latitude/longitude grids (gridType regular_ll) are supported.", file,
			      msgno, field_names[field], pa > 0 ? " at " : "", pa > 0 ? lev : "",
			      gt[0] ? gt : "unknown");
		return BMC_EINPUT;
	}
	s.ni = get_long(h, "Ni", 0);
	s.nj = get_long(h, "Nj", 0);
	s.lat_first = get_double(h, "latitudeOfFirstGridPointInDegrees", NAN);
	s.lat_last = get_double(h, "latitudeOfLastGridPointInDegrees", NAN);
	s.lon_first = get_double(h, "longitudeOfFirstGridPointInDegrees", NAN);
	s.lon_last = get_double(h, "longitudeOfLastGridPointInDegrees", NAN);
	s.ineg = get_long(h, "iScansNegatively", 0);
	s.jpos = get_long(h, "jScansPositively", 0);
	s.jcons = get_long(h, "jPointsAreConsecutive", 0);
	if (s.ni < 2 || s.nj < 2 || !isfinite(s.lat_first) || !isfinite(s.lat_last) ||
	    !isfinite(s.lon_first) || !isfinite(s.lon_last) ||
	    get_long(h, "alternativeRowScanning", 0) != 0) {
		bmc_cause_set(cause, "%s: message %d (%s) has a grid this reader cannot use (%ld x %ld "
			      "points, or alternating row scanning); it needs at least 2 x 2 points "
			      "scanned row by row.", file, msgno, field_names[field], s.ni, s.nj);
		return BMC_EINPUT;
	}
	if (!L->have_sig) {
		L->sig = s;
		L->have_sig = 1;
		L->sig_file = fi;
	} else if (!sig_equal(&s, &L->sig)) {
		sig_text(&s, a, sizeof a);
		sig_text(&L->sig, b, sizeof b);
		bmc_cause_set(cause, "%s: message %d (%s%s%s) is on a grid of %s, but %s has %s; all "
			      "messages must share one grid.", file, msgno, field_names[field],
			      pa > 0 ? " at " : "", pa > 0 ? lev : "", a, L->files[L->sig_file], b);
		return BMC_EINPUT;
	}
	if (codes_get_size(h, "values", &n) != 0 || n != (size_t)(s.ni * s.nj)) {
		bmc_cause_set(cause, "%s: message %d (%s) holds %zu values for a %ld x %ld grid; the file "
			      "is corrupt.", file, msgno, field_names[field], n, s.ni, s.nj);
		return BMC_EINPUT;
	}
	if (n > L->bufcap) {
		double *nb = realloc(L->buf, n * sizeof *nb);

		if (nb == NULL)
			return BMC_ENOMEM;
		L->buf = nb;
		L->bufcap = n;
	}
	k = n;
	if (guarded_get_values(L, h, L->buf, &k) != 0 || k != n) {
		bmc_cause_set(cause, "%s: message %d (%s) could not be decoded%s%s; the file is corrupt.",
			      file, msgno, field_names[field], assert_text[0] ? ": " : "", assert_text);
		assert_text[0] = '\0';
		return BMC_EINPUT;
	}
	missing = get_double(h, "missingValue", 9999.0);
	nmiss = get_long(h, "bitmapPresent", 0) ? get_long(h, "numberOfMissing", 0) : 0;
	if (nmiss > 0 && field <= RF_V) {
		bmc_cause_set(cause, "%s: message %d (%s at %s) has %ld missing values (a bitmap); the "
			      "fields gh, t, u and v must be complete.", file, msgno,
			      field_names[field], lev, nmiss);
		return BMC_EINPUT;
	}
	memset(&r, 0, sizeof r);
	r.field = field;
	r.pa = pa;
	r.time = civil_seconds(get_long(h, "validityDate", 19700101), get_long(h, "validityTime", 0));
	r.member = get_long(h, "perturbationNumber", 0);
	r.file = fi;
	note_file(L, h, fi, &s, r.time);
	if ((r.data = malloc(n * sizeof *r.data)) == NULL)
		return BMC_ENOMEM;
	for (jr = 0; jr < s.nj; jr++) {
		long j = s.jpos ? jr : s.nj - 1 - jr;

		for (ic = 0; ic < s.ni; ic++) {
			long i = s.ineg ? s.ni - 1 - ic : ic;
			size_t src = s.jcons ? (size_t)(ic * s.nj + jr) : (size_t)(jr * s.ni + ic);
			double v = L->buf[src];

			if (nmiss > 0 && v == missing)
				v = 0.0;
			r.data[j * s.ni + i] = (float)(v / divisor);
		}
	}
	if (add_rec(L, &r) != BMC_OK) {
		free(r.data);
		return BMC_ENOMEM;
	}
	return BMC_OK;
}

/* Walks the message headers of f: a message whose length field says it runs past the end of the
 * file is refused here, before eccodes allocates that length. Leaves f at the start. */
static int
check_lengths(FILE *f, const char *file, char **cause)
{
	unsigned char hd[16];
	unsigned long long len, pos = 0, size;
	int k, msgno = 0;

	if (fseek(f, 0, SEEK_END) != 0)
		return BMC_OK;
	size = (unsigned long long)ftell(f);
	while (pos + 16 <= size && fseek(f, (long)pos, SEEK_SET) == 0 &&
	       fread(hd, 1, sizeof hd, f) == sizeof hd && memcmp(hd, "GRIB", 4) == 0) {
		msgno++;
		if (hd[7] == 2) {
			for (len = 0, k = 8; k < 16; k++)
				len = len << 8 | hd[k];
		} else if (hd[7] == 1) {
			len = (unsigned long long)hd[4] << 16 | (unsigned long long)hd[5] << 8 | hd[6];
			if (len & 0x800000)
				break; /* a large GRIB 1 message: its length is coded further in */
		} else {
			bmc_cause_set(cause, "%s is corrupt or not a GRIB file: message %d (at byte %llu) "
				      "claims GRIB edition %d; the weather files must be GRIB edition 1 or "
				      "2.", file, msgno, pos, hd[7]);
			return BMC_EINPUT;
		}
		if (len < 16 || len > size - pos) {
			bmc_cause_set(cause, "%s is truncated or corrupt after %d GRIB message%s: the "
				      "next one (at byte %llu) says it is %llu bytes long, but the file has "
				      "%llu bytes from there; a GRIB file must hold whole messages.", file,
				      msgno - 1, msgno == 2 ? "" : "s", pos, len, size - pos);
			return BMC_EINPUT;
		}
		if (fseek(f, (long)(pos + len - 4), SEEK_SET) != 0 || fread(hd, 1, 4, f) != 4 ||
		    memcmp(hd, "7777", 4) != 0) {
			bmc_cause_set(cause, "%s is corrupt: GRIB message %d (at byte %llu, %llu bytes "
				      "long) does not end with its 7777 marker; a GRIB file must hold "
				      "whole messages.", file, msgno, pos, len);
			return BMC_EINPUT;
		}
		pos += len;
	}
	rewind(f);
	return BMC_OK;
}

static int
read_file(struct loader *L, int fi, char **cause)
{
	const char *file = L->files[fi];
	codes_context *ctx = codes_context_get_default();
	char sn[64], tol[64];
	codes_handle *h;
	int err = 0, msgno = 0, rc = BMC_OK, field;
	double pa;
	FILE *f;

	if ((f = fopen(file, "rb")) == NULL) {
		bmc_cause_set(cause, "cannot open the weather file %s: %s.", file, strerror(errno));
		return BMC_EINPUT;
	}
	if ((rc = check_lengths(f, file, cause)) != BMC_OK) {
		fclose(f);
		return rc;
	}
	for (;;) {
		h = codes_handle_new_from_file(ctx, f, PRODUCT_GRIB, &err);
		if (h == NULL) {
			if (err != 0 && msgno == 0) {
				bmc_cause_set(cause, "%s is corrupt or not a GRIB file (eccodes: %s); "
					      "the weather files must be GRIB (edition 1 or 2).", file,
					      codes_get_error_message(err));
				rc = BMC_EINPUT;
			} else if (err != 0) {
				bmc_cause_set(cause, "%s is truncated or corrupt after %d GRIB message%s "
					      "(eccodes: %s); a GRIB file must hold whole messages.",
					      file, msgno, msgno == 1 ? "" : "s",
					      codes_get_error_message(err));
				rc = BMC_EINPUT;
			}
			break;
		}
		msgno++;
		get_str(h, "shortName", sn, sizeof sn);
		get_str(h, "typeOfLevel", tol, sizeof tol);
		pa = message_pressure(h, tol);
		for (field = 0; field < RF_N; field++)
			if (strcmp(sn, field_names[field]) == 0)
				break;
		if (strcmp(sn, "wz") == 0)
			field = RF_W;
		if (strcmp(sn, "z") == 0)
			field = RF_GH; /* geopotential (ERA5), m2/s2: divided by g0 */
		if (field < RF_OROG && pa <= 0.0)
			field = RF_N; /* not on an isobaric level: not ours */
		if (field < RF_N) {
			rc = read_message(L, h, fi, msgno, field, pa,
					  strcmp(sn, "z") == 0 ? BMC_G0 : 1.0, cause);
			/* eccodes's "w" is omega (Pa/s), converted later; "wz" is already m/s:
			 * its record is marked with a negative field number. */
			if (rc == BMC_OK && field == RF_W && strcmp(sn, "wz") == 0)
				L->recs[L->nrecs - 1].field = -RF_W - 1;

		}
		codes_handle_delete(h);
		if (rc != BMC_OK)
			break;
	}
	fclose(f);
	if (rc == BMC_OK && msgno == 0) {
		bmc_cause_set(cause, "%s holds no GRIB message; the weather files must be GRIB (edition "
			      "1 or 2).", file);
		rc = BMC_EINPUT;
	}
	return rc;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Sorted unique values of an array (in place); returns the count. */
static int
unique(double *v, int n)
{
	int i, m = 0;

	qsort(v, (size_t)n, sizeof *v, cmp_double);
	for (i = 0; i < n; i++)
		if (m == 0 || v[i] != v[m - 1])
			v[m++] = v[i];
	return m;
}

static int
find(const double *v, int n, double x)
{
	int i;

	for (i = 0; i < n; i++)
		if (v[i] == x)
			return i;
	return -1;
}

static void
files_text(const struct loader *L, char *buf, size_t len)
{
	if (L->nfiles == 1)
		snprintf(buf, len, "%s", L->files[0]);
	else
		snprintf(buf, len, "%s (and %d more file%s)", L->files[0], L->nfiles - 1,
			 L->nfiles == 2 ? "" : "s");
}

void
bmc_grid_free(struct bmc_grid *g)
{
	if (g == NULL)
		return;
	free(g->lev_pa);
	free(g->lnp);
	free(g->times);
	free(g->members);
	free(g->col);
	free(g->ext);
	free(g->orog);
	free(g->lsm);
	free(g->files);
	free(g->time_file);
	free(g->src_file);
	free(g);
}

/* Builds the grid from the records: levels, times and members of u; gh, t, u, v on each. */
static int
assemble(struct loader *L, struct bmc_grid **out, char **cause)
{
	struct bmc_grid *g;
	double *lev = NULL, *tim = NULL, *mem = NULL;
	int nlev = 0, ntim = 0, nmem = 0, r, f, k, it, im, rc = BMC_EINPUT;
	int *slot = NULL;           /* per (time, member, level, field): record index */
	size_t nnode, n, c, nb;
	char files[320], lev_s[32], tim_s[32];
	int have[RF_N] = { 0 };

	files_text(L, files, sizeof files);
	for (r = 0; r < L->nrecs; r++) {
		f = L->recs[r].field < 0 ? RF_W : L->recs[r].field;
		have[f] = 1;
	}
	for (f = RF_GH; f <= RF_V; f++) {
		if (!have[f]) {
			bmc_cause_set(cause, "%s: the weather data have no %s on isobaric levels; the "
				      "fields gh (geopotential height), t, u and v are required.", files,
				      field_names[f]);
			return BMC_EINPUT;
		}
	}
	lev = malloc((size_t)L->nrecs * sizeof *lev);
	tim = malloc((size_t)L->nrecs * sizeof *tim);
	mem = malloc((size_t)L->nrecs * sizeof *mem);
	g = calloc(1, sizeof *g);
	if (lev == NULL || tim == NULL || mem == NULL || g == NULL) {
		rc = BMC_ENOMEM;
		goto fail;
	}
	for (r = 0; r < L->nrecs; r++) {
		if (L->recs[r].field != RF_U)
			continue;
		lev[nlev++] = L->recs[r].pa;
		tim[ntim++] = L->recs[r].time;
		mem[nmem++] = (double)L->recs[r].member;
	}
	nlev = unique(lev, nlev);
	ntim = unique(tim, ntim);
	nmem = unique(mem, nmem);
	if (nlev < 2) {
		bmc_cause_set(cause, "%s: the weather data hold u on %d isobaric level; at least two "
			      "levels are needed.", files, nlev);
		goto fail;
	}
	/* Levels from the highest pressure up. */
	for (k = 0; k < nlev / 2; k++) {
		double x = lev[k];

		lev[k] = lev[nlev - 1 - k];
		lev[nlev - 1 - k] = x;
	}
	n = (size_t)ntim * (size_t)nmem * (size_t)nlev * BMC_GF_N;
	if ((slot = malloc(n * sizeof *slot)) == NULL) {
		rc = BMC_ENOMEM;
		goto fail;
	}
	for (c = 0; c < n; c++)
		slot[c] = -1;
	for (r = 0; r < L->nrecs; r++) {
		struct rec *q = &L->recs[r];
		int fld = q->field < 0 ? RF_W : q->field;

		if (fld >= BMC_GF_N)
			continue;
		k = find(lev, nlev, q->pa);
		it = find(tim, ntim, q->time);
		im = find(mem, nmem, (double)q->member);
		if (k < 0 || it < 0 || im < 0)
			continue; /* a level, time or member without u: not used */
		slot[(((size_t)it * nmem + im) * nlev + k) * BMC_GF_N + fld] = r; /* later files win */
	}
	for (it = 0; it < ntim; it++)
		for (im = 0; im < nmem; im++)
			for (k = 0; k < nlev; k++)
				for (f = RF_GH; f <= RF_V; f++) {
					if (slot[(((size_t)it * nmem + im) * nlev + k) * BMC_GF_N + f] >= 0)
						continue;
					level_text(lev[k], lev_s, sizeof lev_s);
					bmc_grib_time_text(tim[it], tim_s, sizeof tim_s);
					bmc_cause_set(cause, "%s: the field %s at %s, valid %s, member %g is "
						      "missing; gh, t, u and v are required on every level "
						      "that has u.", files, field_names[f], lev_s, tim_s,
						      mem[im]);
					goto fail;
				}

	g->nlat = (int)L->sig.nj;
	g->nlon = (int)L->sig.ni;
	g->nlev = nlev;
	g->ntime = ntim;
	g->nmem = nmem;
	g->lat0 = L->sig.jpos ? L->sig.lat_first : L->sig.lat_last;
	g->dlat = fabs(L->sig.lat_last - L->sig.lat_first) / (double)(g->nlat - 1);
	g->lon0 = L->sig.ineg ? L->sig.lon_last : L->sig.lon_first;
	{
		double span = L->sig.ineg ? L->sig.lon_first - L->sig.lon_last
					  : L->sig.lon_last - L->sig.lon_first;

		while (span < 0.0)
			span += 360.0;
		while (span > 360.0)
			span -= 360.0;
		g->dlon = span / (double)(g->nlon - 1);
	}
	if (g->dlat <= 0.0 || g->dlon <= 0.0) {
		bmc_cause_set(cause, "%s: the grid has a zero latitude or longitude step; the file is "
			      "corrupt.", files);
		goto fail;
	}
	g->global_lon = fabs(g->dlon * (double)g->nlon - 360.0) < 1e-3;
	snprintf(g->first_file, sizeof g->first_file, "%s", L->files[0]);
	g->nfiles = L->nfiles;
	nnode = (size_t)g->nlat * (size_t)g->nlon;
	nb = (size_t)BMC_GF_N * (size_t)nlev;
	g->lev_pa = malloc((size_t)nlev * sizeof *g->lev_pa);
	g->lnp = malloc((size_t)nlev * sizeof *g->lnp);
	g->times = malloc((size_t)ntim * sizeof *g->times);
	g->members = malloc((size_t)nmem * sizeof *g->members);
	g->col = calloc((size_t)ntim * nmem * nnode * nb, sizeof *g->col);
	g->ext = malloc((size_t)ntim * nmem * nnode * 4 * sizeof *g->ext);
	g->time_file = calloc((size_t)ntim, sizeof *g->time_file);
	g->src_file = malloc(n * sizeof *g->src_file);
	g->files = calloc((size_t)L->nfiles, sizeof *g->files);
	if (g->lev_pa == NULL || g->lnp == NULL || g->times == NULL || g->members == NULL ||
	    g->col == NULL || g->ext == NULL || g->time_file == NULL || g->src_file == NULL ||
	    g->files == NULL) {
		rc = BMC_ENOMEM;
		goto fail;
	}
	for (k = 0; k < nlev; k++) {
		g->lev_pa[k] = lev[k];
		g->lnp[k] = log(lev[k]);
	}
	for (it = 0; it < ntim; it++)
		g->times[it] = tim[it];
	for (im = 0; im < nmem; im++)
		g->members[im] = (int)mem[im];
	for (c = 0; c < n; c++)
		g->src_file[c] = slot[c] >= 0 ? L->recs[slot[c]].file : -1;
	for (it = 0; it < ntim; it++)
		g->time_file[it] = g->src_file[((size_t)it * nmem * nlev) * BMC_GF_N + BMC_GF_U];
	memcpy(g->files, L->info, (size_t)L->nfiles * sizeof *g->files);
	for (it = 0; it < ntim; it++)
		for (im = 0; im < nmem; im++)
			for (k = 0; k < nlev; k++)
				for (f = 0; f < BMC_GF_N; f++) {
					int ri = slot[(((size_t)it * nmem + im) * nlev + k) * BMC_GF_N + f];
					size_t base = ((size_t)it * nmem + im) * nnode;
					const struct rec *q;
					size_t p;

					if (ri < 0)
						continue; /* w absent on this level: 0 */
					q = &L->recs[ri];
					if (f == BMC_GF_W)
						g->has_w = 1;
					for (p = 0; p < nnode; p++) {
						float *blk = g->col + (base + p) * nb;
						double v = q->data[p];

						if (f == BMC_GF_Z)
							v = bmc_atm_geometric(v);
						BMC_GF(blk, f, k) = (float)v;
					}
				}
	/* w: omega (Pa/s) to m/s with the hydrostatic relation w = -omega R T / (p g0). */
	for (c = 0; c < (size_t)ntim * nmem * nnode; c++) {
		float *blk = g->col + c * nb;
		struct bmc_atm a;

		for (k = 0; k < nlev; k++) {
			int ri;

			it = (int)(c / ((size_t)nmem * nnode));
			im = (int)((c / nnode) % (size_t)nmem);
			ri = slot[(((size_t)it * nmem + im) * nlev + k) * BMC_GF_N + BMC_GF_W];
			if (ri >= 0 && L->recs[ri].field == RF_W)
				BMC_GF(blk, BMC_GF_W, k) = (float)(-(double)BMC_GF(blk, BMC_GF_W, k) *
								   BMC_R_AIR * BMC_GF(blk, BMC_GF_T, k) /
								   (lev[k] * BMC_G0));
		}
		bmc_atm_standard(BMC_GF(blk, BMC_GF_Z, 0), &a);
		g->ext[c * 4 + 0] = (float)a.temperature_k;
		g->ext[c * 4 + 1] = (float)log(a.pressure_pa);
		bmc_atm_standard(BMC_GF(blk, BMC_GF_Z, nlev - 1), &a);
		g->ext[c * 4 + 2] = (float)a.temperature_k;
		g->ext[c * 4 + 3] = (float)log(a.pressure_pa);
	}
	/* Surface fields: the first time and member found. */
	for (r = 0; r < L->nrecs; r++) {
		struct rec *q = &L->recs[r];
		float **dst = q->field == RF_OROG ? &g->orog : q->field == RF_LSM ? &g->lsm : NULL;

		if (dst == NULL || *dst != NULL)
			continue;
		*dst = q->data;
		q->data = NULL;
	}
	g->orog_max = g->orog != NULL ? g->orog[0] : 0.0;
	for (size_t q = 1; g->orog != NULL && q < (size_t)g->nlat * g->nlon; q++)
		if (g->orog[q] > g->orog_max)
			g->orog_max = g->orog[q];
	free(lev);
	free(tim);
	free(mem);
	free(slot);
	*out = g;
	return BMC_OK;
fail:
	free(lev);
	free(tim);
	free(mem);
	free(slot);
	bmc_grid_free(g);
	return rc;
}

int
bmc_grib_load(const char *const *files, int nfiles, struct bmc_grid **out, char **cause)
{
	struct loader L;
	int fi, r, rc = BMC_OK;

	*out = NULL;
	if (nfiles < 1) {
		bmc_cause_set(cause, "no weather file was given; [weather] files names the GRIB files "
			      "of source = gfs.");
		return BMC_EINPUT;
	}
	memset(&L, 0, sizeof L);
	L.files = files;
	L.nfiles = nfiles;
	if ((L.info = calloc((size_t)nfiles, sizeof *L.info)) == NULL) {
		bmc_cause_set(cause, "out of memory while reading the weather file %s.", files[0]);
		return BMC_ENOMEM;
	}
	codes_context_set_logging_proc(codes_context_get_default(), quiet_log);
	codes_set_codes_assertion_failed_proc(on_codes_assertion);
	for (fi = 0; fi < nfiles && rc == BMC_OK; fi++)
		rc = read_file(&L, fi, cause);
	if (rc == BMC_OK)
		rc = assemble(&L, out, cause);
	if (rc == BMC_ENOMEM)
		bmc_cause_set(cause, "out of memory while reading the weather file %s.", files[0]);
	for (r = 0; r < L.nrecs; r++)
		free(L.recs[r].data);
	free(L.recs);
	free(L.buf);
	free(L.msg);
	free(L.info);
	return rc;
}
