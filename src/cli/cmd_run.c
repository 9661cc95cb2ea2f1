/* balloonmc run: the Monte Carlo ensemble with its report, JSON, CSV, KML and GeoJSON. */
#include "config.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "balloonmc/atomic_file.h"
#include "balloonmc/cause.h"
#include "balloonmc/ensemble.h"
#include "balloonmc/json_writer.h"
#include "balloonmc/stats.h"
#include "balloonmc/writers.h"
#include "balloonmc/zones.h"
#include "cli.h"

/* Options of run, shared with sensitivity and bench through this small parser. */
struct run_opts {
	struct bmc_cli_common common;
	long members;            /* 0: the mission's */
	int have_seed;
	uint64_t seed;
	long threads;            /* 0: the mission's */
	const char *only;
	const char *report, *csv, *kml, *geojson;
};

static void
usage(void)
{
	fprintf(stderr, "usage: balloonmc run -m MISSION [-n N] [--seed S] [--threads T] "
		"[--only SRC[,SRC]] [--json] [--report FILE] [--csv FILE] [--kml FILE] "
		"[--geojson FILE] [--set section.key=value]...\n");
}

static int
parse_u64(const char *s, uint64_t *v)
{
	char *end;

	errno = 0;
	if (*s == '-' || *s == '\0')
		return -1;
	*v = strtoull(s, &end, 10);
	return *end != '\0' || errno != 0 ? -1 : 0;
}

static int
parse(const char *cmd, int argc, char **argv, struct run_opts *o)
{
	const char *v;
	int i, r;

	memset(o, 0, sizeof *o);
	for (i = 1; i < argc; i++) {
		const char *a = argv[i];

		if ((r = bmc_cli_common_option(&o->common, argc, argv, &i)) < 0)
			return -1;
		if (r == 1)
			continue;
		if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
			usage();
			return -1;
		}
		if (strcmp(a, "-n") == 0 || strcmp(a, "--members") == 0) {
			if ((v = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
			if (bmc_cli_parse_int(v, &o->members) != 0 || o->members < 1 ||
			    o->members > 10000000) {
				bmc_cli_error(cmd, "-n %s: the number of members must be a whole number "
					      "from 1 to 10000000.", v);
				return -1;
			}
		} else if (strcmp(a, "--seed") == 0) {
			if ((v = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
			if (parse_u64(v, &o->seed) != 0) {
				bmc_cli_error(cmd, "--seed %s: the seed must be a whole number from 0 "
					      "to 18446744073709551615.", v);
				return -1;
			}
			o->have_seed = 1;
		} else if (strcmp(a, "--threads") == 0) {
			if ((v = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
			if (bmc_cli_parse_int(v, &o->threads) != 0 || o->threads < 1 ||
			    o->threads > 1024) {
				bmc_cli_error(cmd, "--threads %s: the thread count must be a whole "
					      "number from 1 to 1024.", v);
				return -1;
			}
		} else if (strcmp(cmd, "run") == 0 && strcmp(a, "--only") == 0) {
			if ((o->only = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
		} else if (strcmp(cmd, "bench") != 0 && strcmp(a, "--report") == 0) {
			if ((o->report = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
		} else if (strcmp(cmd, "run") == 0 && strcmp(a, "--csv") == 0) {
			if ((o->csv = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
		} else if (strcmp(cmd, "run") == 0 && strcmp(a, "--kml") == 0) {
			if ((o->kml = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
		} else if (strcmp(cmd, "run") == 0 && strcmp(a, "--geojson") == 0) {
			if ((o->geojson = bmc_cli_value(cmd, argc, argv, &i)) == NULL)
				return -1;
		} else {
			bmc_cli_error(cmd, "unknown option '%s'; see balloonmc(1).", a);
			return -1;
		}
	}
	return 0;
}

struct progress {
	atomic_int last;
	const char *what;
};

static void
progress_fn(void *user, int done, int total)
{
	struct progress *p = user;
	int pct = total > 0 ? (int)(100.0 * done / total) : 100;
	int last = atomic_load(&p->last);

	if (pct > last && atomic_compare_exchange_strong(&p->last, &last, pct))
		fprintf(stderr, "\r%s: %3d%% (%d of %d members)", p->what, pct, done, total);
}

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

typedef int (*writer_fn)(FILE *f, const struct bmc_run_view *v);

static int
write_csv(FILE *f, const struct bmc_run_view *v)
{
	return bmc_csv_write_members(f, v->r, v->n);
}

/* Writes the requested files to temporary names, then renames them all, unless a write failed
 * or a signal came: then none is left under its final name. Returns an exit status. */
static int
write_files(const char *const *paths, const writer_fn *fns, int n, const struct bmc_run_view *v)
{
	bmc_afile *af[4] = { NULL, NULL, NULL, NULL };
	char *cause = NULL;
	int i, rc = BMC_OK;

	for (i = 0; i < n && rc == BMC_OK; i++) {
		if (paths[i] == NULL)
			continue;
		if ((rc = bmc_afile_open(paths[i], &af[i], &cause)) != BMC_OK)
			break;
		if (fns[i](bmc_afile_stream(af[i]), v) != BMC_OK) {
			bmc_cause_set(&cause, "%s: writing failed (%s).", paths[i], strerror(errno));
			rc = BMC_EIO;
		}
	}
	if (rc == BMC_OK && bmc_cli_interrupted)
		rc = BMC_ECANCEL;
	for (i = 0; i < n; i++) {
		if (af[i] == NULL)
			continue;
		if (rc == BMC_OK)
			rc = bmc_afile_commit(af[i], &cause);
		else
			bmc_afile_abort(af[i]);
		af[i] = NULL;
	}
	if (rc != BMC_OK && rc != BMC_ECANCEL)
		fprintf(stderr, "balloonmc run: %s\n", cause != NULL ? cause : "cannot write the output.");
	free(cause);
	return rc == BMC_OK ? 0 : rc == BMC_ECANCEL ? 130 : rc == BMC_EINPUT ? 2 : 1;
}

int
bmc_cmd_run(int argc, char **argv)
{
	struct run_opts o;
	struct bmc_mission m;
	struct bmc_study study;
	struct bmc_ensemble_spec spec;
	struct bmc_flight_result det;
	struct bmc_member_result *res = NULL;
	struct bmc_stats st;
	struct bmc_run_view view;
	struct progress prog;
	bmc_track *track = NULL;
	bmc_zones *zones = NULL;
	struct bmc_zone_risk *zone_risk = NULL;
	char *cause = NULL;
	int rc, failed = 0, ex = 0, tty;
	double t0;

	if (parse("run", argc, argv, &o) != 0)
		return 2;
	if ((ex = bmc_cli_load_mission(&o.common, &m)) != 0)
		return ex;
	bmc_ensemble_spec_from_mission(&m, &spec);
	if (o.members > 0)
		spec.members = (int)o.members;
	if (o.have_seed)
		spec.seed = o.seed;
	if (o.threads > 0)
		spec.threads = (int)o.threads;
	if (o.only != NULL && bmc_source_parse(o.only, &spec.sources, &cause) != BMC_OK) {
		bmc_cli_error("run", "--only %s: %s", o.only, cause);
		free(cause);
		return 2;
	}
	bmc_cli_catch_signals();
	if ((rc = bmc_study_open(&m, &study, &cause)) != BMC_OK) {
		fprintf(stderr, "balloonmc run: %s\n", cause != NULL ? cause : "cannot set up the study.");
		free(cause);
		return rc == BMC_EFAIL ? 1 : 2;
	}
	spec.setup = study.setup;
	spec.setup.cancel = &bmc_cli_interrupted;
	t0 = now_s();
	track = bmc_track_alloc();
	res = calloc((size_t)spec.members, sizeof *res);
	if (track == NULL || res == NULL) {
		bmc_cli_error("run", "out of memory for %d members.", spec.members);
		ex = 1;
		goto done;
	}
	rc = bmc_ensemble_deterministic(&spec.setup, &det, track, &cause);
	if (rc != BMC_OK) {
		if (rc == BMC_ECANCEL) {
			ex = 130;
			goto done;
		}
		fprintf(stderr, "balloonmc run: the deterministic flight did not land: %s\n",
			cause != NULL ? cause : bmc_flight_end_name(det.end));
		ex = 1;
		goto done;
	}
	spec.have_det = 1;
	spec.det_lat = det.landing_lat;
	spec.det_lon = det.landing_lon;
	tty = bmc_cli_stderr_is_tty() && !bmc_cli_interrupted;
	if (tty) {
		atomic_init(&prog.last, -1);
		prog.what = "run";
		spec.progress = progress_fn;
		spec.progress_user = &prog;
	}
	rc = bmc_ensemble_run(&spec, res, &failed, &cause);
	if (tty)
		fputc('\n', stderr);
	if (rc == BMC_ECANCEL || bmc_cli_interrupted) {
		fprintf(stderr, "balloonmc run: interrupted; no output written.\n");
		ex = 130;
		goto done;
	}
	if (cause != NULL) {
		fprintf(stderr, "balloonmc run: %s\n", cause);
		bmc_cause_free(&cause);
	}
	if (rc != BMC_OK) {
		ex = rc == BMC_EFAIL ? 1 : 2;
		goto done;
	}
	bmc_stats_compute(res, spec.members, det.landing_lat, det.landing_lon, study.weather, &st);
	memset(&view, 0, sizeof view);
	if (m.zones.nfiles > 0) {
		/* Zone risks: landings from the members, overflight from a re-flown sample. */
		if ((rc = bmc_zones_from_mission(&m, &zones, &cause)) != BMC_OK) {
			fprintf(stderr, "balloonmc run: %s\n", cause != NULL ? cause : "bad zone file.");
			ex = 2;
			goto done;
		}
		zone_risk = calloc((size_t)bmc_zones_count(zones) + 1, sizeof *zone_risk);
		if (zone_risk == NULL) {
			ex = 1;
			goto done;
		}
		bmc_zones_risk(zones, res, spec.members, det.landing_lat, det.landing_lon, track,
			       zone_risk);
		rc = bmc_zones_overflight(zones, &spec, spec.members < 100 ? spec.members : 100,
					  zone_risk, &cause);
		if (rc == BMC_ECANCEL || bmc_cli_interrupted) {
			fprintf(stderr, "balloonmc run: interrupted; no output written.\n");
			ex = 130;
			goto done;
		}
		if (rc != BMC_OK) {
			fprintf(stderr, "balloonmc run: %s\n", cause != NULL ? cause : "overflight failed.");
			bmc_cause_free(&cause);
		}
		view.zones = zones;
		view.zone_risk = zone_risk;
	}
	view.mission = &m;
	view.spec = &spec;
	view.r = res;
	view.n = spec.members;
	view.stats = &st;
	view.track = track;
	view.elapsed_s = now_s() - t0;
	view.threads = spec.threads > 0 ? spec.threads : bmc_ensemble_default_threads();
	{
		const char *paths[4] = { o.csv, o.kml, o.geojson, o.report };
		const writer_fn fns[4] = { write_csv, bmc_kml_write_run, bmc_geojson_write_run,
					   bmc_report_run_text };

		if ((ex = write_files(paths, fns, 4, &view)) != 0) {
			if (ex == 130)
				fprintf(stderr, "balloonmc run: interrupted; no output written.\n");
			goto done;
		}
	}
	if (o.common.json) {
		struct bmc_json j;

		bmc_json_init(&j, stdout, 1);
		bmc_json_begin_object(&j, NULL);
		bmc_report_run_json(&j, &view);
		bmc_json_end_object(&j);
		bmc_json_finish(&j);
	} else {
		bmc_report_run_text(stdout, &view);
	}
	if (fflush(stdout) != 0)
		ex = 1;
done:
	free(cause);
	free(res);
	free(zone_risk);
	bmc_zones_free(zones);
	bmc_track_free(track);
	bmc_study_close(&study);
	return ex;
}
