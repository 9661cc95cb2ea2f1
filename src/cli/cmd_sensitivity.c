/* balloonmc sensitivity: one-at-a-time rows, Sobol indices and the tolerance solve. */
#include "config.h"

#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloonmc/atomic_file.h"
#include "balloonmc/cause.h"
#include "balloonmc/ensemble.h"
#include "balloonmc/json_writer.h"
#include "balloonmc/sensitivity.h"
#include "balloonmc/writers.h"
#include "cli.h"

static atomic_int last_pct;

static void
progress_fn(void *user, int done, int total)
{
	int pct = total > 0 ? (int)(100.0 * done / total) : 100;
	int last = atomic_load(&last_pct);

	(void)user;
	if (pct > last && atomic_compare_exchange_strong(&last_pct, &last, pct))
		fprintf(stderr, "\rsensitivity: %3d%% (%d of %d flights)", pct, done, total);
}

int
bmc_cmd_sensitivity(int argc, char **argv)
{
	struct bmc_cli_common c;
	struct bmc_mission m;
	struct bmc_study study;
	struct bmc_ensemble_spec spec;
	struct bmc_flight_result det;
	struct bmc_sensitivity *s = NULL;
	const char *report = NULL, *v;
	char *cause = NULL;
	long n = 0;
	int i, r, rc, ex = 0, tty;

	memset(&c, 0, sizeof c);
	for (i = 1; i < argc; i++) {
		if ((r = bmc_cli_common_option(&c, argc, argv, &i)) < 0)
			return 2;
		if (r == 1)
			continue;
		if (strcmp(argv[i], "-n") == 0 || strcmp(argv[i], "--members") == 0) {
			if ((v = bmc_cli_value("sensitivity", argc, argv, &i)) == NULL)
				return 2;
			if (bmc_cli_parse_int(v, &n) != 0 || n < 2 || n > 1000000) {
				bmc_cli_error("sensitivity", "-n %s: the members per run must be a whole "
					      "number from 2 to 1000000.", v);
				return 2;
			}
		} else if (strcmp(argv[i], "--report") == 0) {
			if ((report = bmc_cli_value("sensitivity", argc, argv, &i)) == NULL)
				return 2;
		} else {
			bmc_cli_error("sensitivity", "unknown option '%s'; usage: balloonmc sensitivity "
				      "-m MISSION [-n N] [--json] [--report FILE].", argv[i]);
			return 2;
		}
	}
	if ((ex = bmc_cli_load_mission(&c, &m)) != 0)
		return ex;
	bmc_ensemble_spec_from_mission(&m, &spec);
	if (n > 0)
		spec.members = (int)n;
	if (spec.members < 2) {
		bmc_cli_error("sensitivity", "uncertainty.members = %d: a study needs at least 2.",
			      spec.members);
		return 2;
	}
	bmc_cli_catch_signals();
	if ((rc = bmc_study_open(&m, &study, &cause)) != BMC_OK) {
		fprintf(stderr, "balloonmc sensitivity: %s\n",
			cause != NULL ? cause : "cannot set up the study.");
		free(cause);
		return rc == BMC_EFAIL ? 1 : 2;
	}
	spec.setup = study.setup;
	spec.setup.cancel = &bmc_cli_interrupted;
	if ((s = calloc(1, sizeof *s)) == NULL) {
		ex = 1;
		goto done;
	}
	rc = bmc_ensemble_deterministic(&spec.setup, &det, NULL, &cause);
	if (rc != BMC_OK) {
		ex = rc == BMC_ECANCEL ? 130 : 1;
		if (ex == 1)
			fprintf(stderr, "balloonmc sensitivity: the deterministic flight did not land: "
				"%s\n", cause != NULL ? cause : bmc_flight_end_name(det.end));
		goto done;
	}
	tty = bmc_cli_stderr_is_tty();
	if (tty) {
		atomic_init(&last_pct, -1);
		spec.progress = progress_fn;
	}
	rc = bmc_sensitivity_run(&spec, det.landing_lat, det.landing_lon, s, &cause);
	if (tty)
		fputc('\n', stderr);
	if (rc == BMC_ECANCEL || bmc_cli_interrupted) {
		fprintf(stderr, "balloonmc sensitivity: interrupted; no output written.\n");
		ex = 130;
		goto done;
	}
	if (rc != BMC_OK) {
		fprintf(stderr, "balloonmc sensitivity: %s\n",
			cause != NULL ? cause : "the study failed.");
		ex = rc == BMC_EINPUT ? 2 : 1;
		goto done;
	}
	for (i = 0; i < s->nrows; i++)
		if (s->rows[i].stats.failed > 0)
			fprintf(stderr, "balloonmc sensitivity: warning: %d of %d members of the %s run "
				"did not land.\n", s->rows[i].stats.failed, spec.members,
				s->rows[i].name);
	if (report != NULL) {
		bmc_afile *af = NULL;

		if ((rc = bmc_afile_open(report, &af, &cause)) == BMC_OK) {
			if (bmc_report_sensitivity_text(bmc_afile_stream(af), &m, &spec, s) != BMC_OK) {
				bmc_afile_abort(af);
				bmc_cause_set(&cause, "%s: writing the report failed.", report);
				rc = BMC_EIO;
			} else {
				rc = bmc_afile_commit(af, &cause);
			}
		}
		if (rc != BMC_OK) {
			fprintf(stderr, "balloonmc sensitivity: %s\n", cause != NULL ? cause : report);
			ex = 1;
			goto done;
		}
	}
	if (c.json) {
		struct bmc_json j;

		bmc_json_init(&j, stdout, 1);
		bmc_json_begin_object(&j, NULL);
		bmc_report_sensitivity_json(&j, &spec, s);
		bmc_json_end_object(&j);
		bmc_json_finish(&j);
	} else {
		bmc_report_sensitivity_text(stdout, &m, &spec, s);
	}
	if (fflush(stdout) != 0)
		ex = 1;
done:
	free(cause);
	free(s);
	bmc_study_close(&study);
	return ex;
}
