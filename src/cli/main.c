#include "config.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "cli.h"

static void
usage(FILE *f)
{
	fprintf(f,
		"usage: balloonmc [tui] [-m MISSION] [--set section.key=value]...\n"
		"       balloonmc design -m MISSION [--json]\n"
		"       balloonmc fly    -m MISSION [--json] [--csv FILE]\n"
		"       balloonmc run    -m MISSION [-n N] [--seed S] [--threads T] [--only SRC[,SRC]]\n"
		"                        [--json] [--report FILE] [--csv FILE] [--kml FILE] [--geojson FILE]\n"
		"       balloonmc sensitivity -m MISSION [-n N] [--json] [--report FILE]\n"
		"       balloonmc scan   -m MISSION --from TIME --to TIME --every HOURS [--json] [--csv FILE]\n"
		"       balloonmc wind   -m MISSION | -w GRIB... --at LAT,LON,ALT_M[,TIME] [--json]\n"
		"       balloonmc fetch  [--cycle YYYYMMDDHH|latest] [--hours A-B[:STEP]] [--region S,N,W,E]\n"
		"                        [--resolution 0p25|0p50|1p00] [--ensemble N] [--base-url URL] [--out DIR]\n"
		"       balloonmc bench  [-m MISSION] [-n N] [--threads T]\n"
		"See balloonmc(1) and balloonmc-mission(5).\n");
}

static const struct {
	const char *name;
	int (*fn)(int, char **);
} commands[] = {
	{ "design", bmc_cmd_design },
	{ "fly", bmc_cmd_fly },
	{ "run", bmc_cmd_run },
	{ "sensitivity", bmc_cmd_sensitivity },
	{ "scan", bmc_cmd_scan },
	{ "wind", bmc_cmd_wind },
	{ "fetch", bmc_cmd_fetch },
	{ "bench", bmc_cmd_bench },
	{ "tui", bmc_cmd_tui },
};

int
main(int argc, char **argv)
{
	size_t i;

	gsl_set_error_handler_off();
	if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
		usage(stdout);
		return 0;
	}
	if (argc >= 2 && strcmp(argv[1], "--version") == 0) {
		printf("balloonmc %s\n", PACKAGE_VERSION);
		return 0;
	}
	if (argc >= 2 && argv[1][0] != '-') {
		for (i = 0; i < sizeof commands / sizeof commands[0]; i++) {
			if (strcmp(argv[1], commands[i].name) == 0)
				return commands[i].fn(argc - 1, argv + 1);
		}
		fprintf(stderr, "balloonmc: '%s' is not a command; the commands are design, fly, run, "
				"sensitivity, scan, wind, fetch, bench and tui.\n", argv[1]);
		usage(stderr);
		return 2;
	}
	/* No command: the planner (it refuses without a terminal). */
	return bmc_cmd_tui(argc, argv);
}
