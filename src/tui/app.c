/* The planner's main loop: arguments, terminal set-up and restore, signals, the worker thread that
 * runs ensembles and sensitivity studies, and the panel dispatch. Only this thread calls ncurses. */
#include "config.h"

#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "balloonmc/cause.h"
#include "balloonmc/constants.h"
#include "../cli/cli.h"
#include "tui.h"

static volatile sig_atomic_t got_signal;
static int saved_stderr = -1;

static void
on_signal(int sig)
{
	got_signal = sig;
}

double
bmc_tui_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void
bmc_tui_message(struct bmc_tui *t, int role, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(t->msg, sizeof t->msg, fmt, ap);
	va_end(ap);
	t->msg_role = role;
	t->dirty = 1;
}

int
bmc_tui_running(const struct bmc_tui *t)
{
	return t->thread_live;
}

int
bmc_tui_run_stale(const struct bmc_tui *t)
{
	return t->have_run && t->run_gen != t->gen;
}

int
bmc_tui_sens_stale(const struct bmc_tui *t)
{
	return t->have_sens && t->sens_gen != t->gen;
}

/* The weather keys differ (the file must be read again). */
static int
weather_changed(const struct bmc_mission *a, const struct bmc_mission *b)
{
	return memcmp(&a->weather, &b->weather, sizeof a->weather) != 0;
}

int
bmc_tui_prepare(struct bmc_tui *t)
{
	struct bmc_envelope_spec es;
	char *cause = NULL;
	const char *w;

	if (t->wx == NULL || weather_changed(&t->wx_mission, &t->mission)) {
		bmc_weather_free(t->wx);
		t->wx = NULL;
		if (bmc_weather_from_mission(&t->mission, &t->wx, &cause) != BMC_OK) {
			bmc_tui_message(t, BMC_ROLE_ERROR, "%s",
					cause != NULL ? cause : "The weather could not be read.");
			free(cause);
			return -1;
		}
		t->wx_mission = t->mission;
	}
	free(t->wx_warning);
	t->wx_warning = NULL;
	w = bmc_weather_warning(t->wx, t->mission.launch.time,
				t->mission.launch.time + t->mission.flight.max_duration_s,
				t->mission.weather.max_time_gap_h);
	if (w != NULL)
		t->wx_warning = strdup(w);

	memset(&es, 0, sizeof es);
	es.payload_mass_kg = t->mission.balloon.payload_mass_kg;
	es.film_thickness_m = t->mission.balloon.film_thickness_m;
	es.film_density_kgm3 = t->mission.balloon.film_density_kgm3;
	es.target_altitude_m = t->mission.balloon.target_altitude_m;
	es.free_lift = t->mission.balloon.free_lift;
	es.gas_constant = t->mission.balloon.gas == BMC_GAS_HYDROGEN ? BMC_R_HYDROGEN : BMC_R_HELIUM;
	t->env_ok = bmc_envelope_design(&es, &t->env, &cause) == BMC_OK;
	t->env_cause[0] = '\0';
	if (!t->env_ok) {
		snprintf(t->env_cause, sizeof t->env_cause, "%s",
			 cause != NULL ? cause : "The envelope design failed.");
		bmc_tui_message(t, BMC_ROLE_ERROR, "%s", t->env_cause);
		free(cause);
		return -1;
	}
	return 0;
}

/* Progress from the engine's worker threads: keep the largest count seen. */
static void
job_progress(void *user, int done, int total)
{
	struct bmc_tui_job *j = user;
	int old = atomic_load_explicit(&j->done, memory_order_relaxed);

	atomic_store_explicit(&j->total, total, memory_order_relaxed);
	while (done > old && !atomic_compare_exchange_weak_explicit(&j->done, &old, done,
								    memory_order_release,
								    memory_order_relaxed))
		;
}

/* Re-flies members picked at the extremes of the landing distribution (north, south, east, west). */
static void
fly_extremes(struct bmc_tui *t, bmc_flight_ws *ws)
{
	struct bmc_tui_job *j = &t->job;
	struct bmc_flight_result res;
	struct bmc_member mem;
	bmc_wind_pert *pert = NULL;
	char *cause = NULL;
	int i, k, best[BMC_TUI_EXTREMES] = { -1, -1, -1, -1 };

	for (i = 0; i < t->nmembers; i++) {
		const struct bmc_member_result *r = &t->members[i];

		if (r->end != BMC_END_LANDED)
			continue;
		if (best[0] < 0 || r->north_km > t->members[best[0]].north_km)
			best[0] = i;
		if (best[1] < 0 || r->north_km < t->members[best[1]].north_km)
			best[1] = i;
		if (best[2] < 0 || r->east_km > t->members[best[2]].east_km)
			best[2] = i;
		if (best[3] < 0 || r->east_km < t->members[best[3]].east_km)
			best[3] = i;
	}
	if ((j->spec.sources & BMC_SRC_WIND) != 0 &&
	    bmc_wind_pert_alloc(j->wx, &j->spec.wind, &pert, &cause) != BMC_OK) {
		free(cause);
		cause = NULL;
		pert = NULL;
	}
	for (k = 0; k < BMC_TUI_EXTREMES; k++) {
		t->ext_member[k] = -1;
		bmc_track_clear(t->ext_track[k]);
		if (best[k] < 0 || j->cancel)
			continue;
		if (bmc_ensemble_draw(&j->spec, (uint64_t)best[k], &mem) != BMC_OK)
			continue;
		if (pert != NULL)
			bmc_wind_pert_draw(pert, j->spec.seed, (uint64_t)best[k]);
		if (bmc_flight_run(&j->spec.setup, &mem, pert, ws, &res, t->ext_track[k], &cause) ==
		    BMC_OK)
			t->ext_member[k] = best[k];
		free(cause);
		cause = NULL;
	}
	bmc_wind_pert_free(pert);
}

/* The worker: the deterministic flight, then the ensemble or the sensitivity study. */
static void *
job_main(void *arg)
{
	struct bmc_tui *t = arg;
	struct bmc_tui_job *j = &t->job;
	struct bmc_member mem;
	bmc_flight_ws *ws;
	char *cause = NULL;
	int rc;

	ws = bmc_flight_ws_alloc();
	if (ws == NULL) {
		j->status = BMC_ENOMEM;
		goto out;
	}
	j->spec.setup.mission = &j->mission;
	j->spec.setup.envelope = &j->env;
	j->spec.setup.weather = j->wx;
	j->spec.setup.rtol_scale = 1.0;
	j->spec.setup.cancel = &j->cancel;
	j->spec.progress = job_progress;
	j->spec.progress_user = j;

	bmc_member_nominal(&j->mission, &mem);
	if (j->kind == BMC_JOB_RUN) {
		bmc_track_clear(t->det_track);
		rc = bmc_flight_run(&j->spec.setup, &mem, NULL, ws, &t->det, t->det_track, &cause);
		t->det_ok = rc == BMC_OK;
		atomic_store_explicit(&j->det_ready, 1, memory_order_release);
		if (rc != BMC_OK)
			goto fail;
		rc = bmc_ensemble_run(&j->spec, t->members, &t->failed, &cause);
		if (rc == BMC_OK)
			fly_extremes(t, ws);
		j->status = rc;
	} else {
		struct bmc_flight_result det;

		rc = bmc_flight_run(&j->spec.setup, &mem, NULL, ws, &det, NULL, &cause);
		if (rc == BMC_OK)
			rc = bmc_sensitivity_run(&j->spec, det.landing_lat, det.landing_lon, &t->sens,
						 &cause);
		j->status = rc;
	}
fail:
	j->status = rc;
	j->cause = cause;
out:
	bmc_flight_ws_free(ws);
	atomic_store_explicit(&j->finished, 1, memory_order_release);
	return NULL;
}

/* Starts a job on a snapshot of the parameters; the caller checked no job is running. */
static void
job_start(struct bmc_tui *t, int kind)
{
	struct bmc_tui_job *j = &t->job;
	sigset_t block, old;
	int i, n, rc;

	if (t->thread_live) {
		bmc_tui_message(t, BMC_ROLE_ERROR, "A job is running: press c to cancel it first.");
		return;
	}
	if (bmc_tui_prepare(t) != 0)
		return;
	n = t->mission.uncertainty.members;
	if (kind == BMC_JOB_RUN && n > t->members_cap) {
		struct bmc_member_result *m = realloc(t->members, (size_t)n * sizeof *m);
		struct bmc_member_result *l = realloc(t->land, (size_t)n * sizeof *l);

		if (m != NULL)
			t->members = m;
		if (l != NULL)
			t->land = l;
		if (m == NULL || l == NULL) {
			bmc_tui_message(t, BMC_ROLE_ERROR, "Out of memory for %d members.", n);
			return;
		}
		t->members_cap = n;
	}
	free(j->cause);
	memset(j, 0, sizeof *j);
	j->kind = kind;
	j->mission = t->mission;
	j->env = t->env;
	j->wx = t->wx;
	bmc_ensemble_spec_from_mission(&j->mission, &j->spec);
	j->t0 = bmc_tui_now();
	atomic_store(&j->total, kind == BMC_JOB_RUN ? n : 0);
	if (kind == BMC_JOB_RUN) {
		for (i = 0; i < n; i++)
			__atomic_store_n(&t->members[i].end, -1, __ATOMIC_RELAXED);
		t->nmembers = n;
		t->nland = 0;
		t->st_ok = 0;
		t->have_run = 0;
		t->tracks_ok = 0;
		t->det_ok = 0;
		t->run_gen = t->gen;
		t->run_cancelled = 0;
	} else {
		t->sens_ok = 0;
		t->have_sens = 0;
		t->sens_gen = t->gen;
	}
	/* The worker must not take the signals meant for the main loop. */
	sigemptyset(&block);
	sigaddset(&block, SIGINT);
	sigaddset(&block, SIGTERM);
	sigaddset(&block, SIGWINCH);
	pthread_sigmask(SIG_BLOCK, &block, &old);
	rc = pthread_create(&t->thread, NULL, job_main, t);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (rc != 0) {
		bmc_tui_message(t, BMC_ROLE_ERROR, "Cannot start the worker thread: %s.", strerror(rc));
		return;
	}
	t->thread_live = 1;
	bmc_tui_message(t, BMC_ROLE_NORMAL, kind == BMC_JOB_RUN ? "Running %d members..." :
			"Running the sensitivity study (%d members per row)...", n);
}

/* Copies the members written so far into t->land and recomputes the statistics. */
static void
collect_landed(struct bmc_tui *t, int final)
{
	int i, n = 0;

	if (t->members == NULL)
		return;
	if (!final && !atomic_load_explicit(&t->job.det_ready, memory_order_acquire))
		return;
	for (i = 0; i < t->nmembers; i++) {
		int end = final ? t->members[i].end
				: __atomic_load_n(&t->members[i].end, __ATOMIC_ACQUIRE);

		if (end != BMC_END_LANDED)
			continue;
		t->land[n] = t->members[i];
		if (!isfinite(t->land[n].landing_lat) || !isfinite(t->land[n].landing_lon) ||
		    fabs(t->land[n].landing_lat) > 90.0)
			continue;
		n++;
	}
	t->nland = n;
	t->st_ok = t->det_ok && n > 0 &&
		   bmc_stats_compute(t->land, n, t->det.landing_lat, t->det.landing_lon, t->wx,
				     &t->st) == BMC_OK;
	t->st_time = bmc_tui_now();
}

/* Joins a finished worker and adopts its results. */
static void
job_reap(struct bmc_tui *t)
{
	struct bmc_tui_job *j = &t->job;
	double el;

	pthread_join(t->thread, NULL);
	t->thread_live = 0;
	el = bmc_tui_now() - j->t0;
	if (j->kind == BMC_JOB_RUN) {
		collect_landed(t, 1);
		t->have_run = t->det_ok;
		t->run_elapsed = el;
		t->tracks_ok = j->status == BMC_OK;
		if (j->status == BMC_OK) {
			bmc_tui_message(t, BMC_ROLE_OK, "Done: %d members, %d failed, in %.1f s (%.0f/s).",
					t->nmembers, t->failed, el, el > 0 ? t->nmembers / el : 0.0);
		} else if (j->status == BMC_ECANCEL) {
			t->run_cancelled = 1;
			bmc_tui_message(t, BMC_ROLE_STALE, "Cancelled: showing the %d members that landed.",
					t->nland);
		} else {
			bmc_tui_message(t, BMC_ROLE_ERROR, "%s",
					j->cause != NULL ? j->cause : "The run failed.");
		}
	} else {
		t->sens_elapsed = el;
		t->sens_ok = t->have_sens = j->status == BMC_OK;
		if (j->status == BMC_OK)
			bmc_tui_message(t, BMC_ROLE_OK, "Sensitivity done in %.1f s.", el);
		else if (j->status == BMC_ECANCEL)
			bmc_tui_message(t, BMC_ROLE_STALE, "The sensitivity study was cancelled.");
		else
			bmc_tui_message(t, BMC_ROLE_ERROR, "%s",
					j->cause != NULL ? j->cause : "The sensitivity study failed.");
	}
	t->dirty = 1;
}

static void
job_cancel_and_wait(struct bmc_tui *t)
{
	if (!t->thread_live)
		return;
	__atomic_store_n(&t->job.cancel, 1, __ATOMIC_RELEASE);
	job_reap(t);
}

/* Sends library chatter on stderr to a log file while curses owns the screen. */
static void
stderr_to_log(struct bmc_tui *t)
{
	const char *dir = getenv("TMPDIR");
	int fd;

	if (getenv("BALLOONMC_TUI_LOG") != NULL)
		snprintf(t->log_path, sizeof t->log_path, "%s", getenv("BALLOONMC_TUI_LOG"));
	else
		snprintf(t->log_path, sizeof t->log_path, "%s/balloonmc-tui-%ld.log",
			 dir != NULL && dir[0] != '\0' ? dir : "/tmp", (long)getpid());
	fd = open(t->log_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
	if (fd < 0) {
		t->log_path[0] = '\0';
		return;
	}
	fflush(stderr);
	saved_stderr = dup(STDERR_FILENO);
	dup2(fd, STDERR_FILENO);
	close(fd);
}

/* Puts stderr back, and removes the log when nothing was written to it. */
static void
stderr_restore(struct bmc_tui *t)
{
	FILE *f;
	long size = 0;

	if (saved_stderr < 0)
		return;
	fflush(stderr);
	dup2(saved_stderr, STDERR_FILENO);
	close(saved_stderr);
	saved_stderr = -1;
	if (t->log_path[0] == '\0')
		return;
	if ((f = fopen(t->log_path, "r")) != NULL) {
		fseek(f, 0, SEEK_END);
		size = ftell(f);
		fclose(f);
	}
	if (size > 0)
		fprintf(stderr, "balloonmc: messages from the planner were written to %s\n",
			t->log_path);
	else
		unlink(t->log_path);
}

static void
draw_title(struct bmc_tui *t)
{
	int i, x = 0;
	const char *name = t->mission.path[0] != '\0' ? t->mission.path : "defaults";
	const char *slash = strrchr(name, '/');

	bmc_tui_fill(0, 0, 1, COLS, BMC_ROLE_TITLE);
	bmc_tui_put(0, 0, COLS, BMC_ROLE_TITLE, " balloonmc ");
	x = 11;
	for (i = 0; i < bmc_tui_npanels && x < COLS; i++) {
		char lab[32];
		int n = snprintf(lab, sizeof lab, " %d %s ", bmc_tui_panels[i].key - '0',
				 bmc_tui_panels[i].name);

		bmc_tui_put(0, x, COLS - x, i == t->view ? BMC_ROLE_TAB_ACTIVE : BMC_ROLE_TAB, "%s", lab);
		x += n;
	}
	if (slash != NULL)
		name = slash + 1;
	if (x + 2 < COLS && COLS - x > 12)
		bmc_tui_put(0, x + 1, COLS - x - 1, BMC_ROLE_TITLE, " %s", name);
}

/* Draws every part of the screen once; one doupdate() per loop turn. */
static void
draw_all(struct bmc_tui *t)
{
	struct bmc_tui_rect r;

	erase();
	if (LINES < 10 || COLS < 40) {
		bmc_tui_put(0, 0, COLS, BMC_ROLE_ERROR, "The terminal is too small (%dx%d).", COLS,
			    LINES);
		bmc_tui_put(1, 0, COLS, BMC_ROLE_NORMAL, "The planner needs 80x24; q quits.");
	} else {
		draw_title(t);
		r.y = 1;
		r.x = 0;
		r.h = LINES - 3;
		r.w = COLS;
		bmc_tui_panels[t->view].draw(t, r);
		bmc_tui_progress_draw(t, LINES - 2, COLS);
		bmc_tui_keys_draw(t, LINES - 1, COLS);
		if (t->help)
			bmc_tui_draw_help(t);
	}
	wnoutrefresh(stdscr);
	doupdate();
	t->dirty = 0;
}

static void
resize_all(struct bmc_tui *t)
{
	struct bmc_tui_rect r = { 1, 0, LINES - 3, COLS };
	int i;

	for (i = 0; i < bmc_tui_npanels; i++)
		if (bmc_tui_panels[i].resize != NULL)
			bmc_tui_panels[i].resize(t, r);
	t->dirty = 1;
}

/* Global keys first, then the current panel's. */
static int
handle_key(struct bmc_tui *t, int ch)
{
	int flags, i;

	if (t->help) {
		t->help = 0;
		return BMC_TUI_REDRAW | (ch == 'q' ? BMC_TUI_QUIT : 0);
	}
	if (t->form.editing)
		return bmc_tui_panels[t->view].key_fn(t, ch);
	switch (ch) {
	case '?':
	case KEY_F(1):
		t->help = 1;
		return BMC_TUI_REDRAW;
	case 'q':
	case 'Q':
		return BMC_TUI_QUIT;
	case 'r':
		return BMC_TUI_RERUN;
	case 'S':
		return BMC_TUI_SENS;
	case 'c':
	case 27:
		if (t->thread_live) {
			__atomic_store_n(&t->job.cancel, 1, __ATOMIC_RELEASE);
			bmc_tui_message(t, BMC_ROLE_STALE, "Cancelling...");
		}
		return BMC_TUI_REDRAW;
	case '\t':
		t->view = (t->view + 1) % bmc_tui_npanels;
		return BMC_TUI_REDRAW;
	case KEY_BTAB:
		t->view = (t->view + bmc_tui_npanels - 1) % bmc_tui_npanels;
		return BMC_TUI_REDRAW;
	case 'e':
	case 'p':
		for (i = 0; i < bmc_tui_npanels; i++)
			if (bmc_tui_panels[i].key_fn == bmc_tui_form_key)
				t->view = i;
		return BMC_TUI_REDRAW;
	case 12: /* ^L */
		clearok(curscr, TRUE);
		return BMC_TUI_REDRAW;
	case KEY_RESIZE:
		resize_all(t);
		return BMC_TUI_REDRAW;
	default:
		break;
	}
	for (i = 0; i < bmc_tui_npanels; i++) {
		if (ch == bmc_tui_panels[i].key) {
			t->view = i;
			return BMC_TUI_REDRAW;
		}
	}
	flags = bmc_tui_panels[t->view].key_fn != NULL ? bmc_tui_panels[t->view].key_fn(t, ch) : 0;
	return flags;
}

static int
usage_error(const char *msg)
{
	fprintf(stderr, "balloonmc tui: %s\nusage: balloonmc [tui] [-m MISSION] "
		"[--set section.key=value]...\n", msg);
	return 2;
}

/* Parses the arguments, loads the mission, then runs the loop until q, a signal or an error. */
int
bmc_cmd_tui(int argc, char **argv)
{
	struct bmc_cli_common common;
	struct bmc_tui *t;
	struct sigaction sa, old_int, old_term;
	double last_progress = 0;
	int i, rc, quit = 0, status = 0, k;

	memset(&common, 0, sizeof common);
	for (i = 1; i < argc; i++) {
		rc = bmc_cli_common_option(&common, argc, argv, &i);
		if (rc < 0)
			return 2;
		if (rc == 0) {
			char m[256];

			snprintf(m, sizeof m, "unknown option '%s'.", argv[i]);
			return usage_error(m);
		}
	}
	if (common.json)
		return usage_error("--json is for the batch commands; the planner draws on the terminal.");
	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		fprintf(stderr, "balloonmc: the planner needs a terminal, but %s not one. Use the batch "
			"commands instead: balloonmc run, fly, design, sensitivity or scan "
			"(balloonmc --help, balloonmc(1)).\n",
			!isatty(STDIN_FILENO) ? "standard input is" : "standard output is");
		return 2;
	}
	t = calloc(1, sizeof *t);
	if (t == NULL) {
		fprintf(stderr, "balloonmc: out of memory.\n");
		return 1;
	}
	if ((rc = bmc_cli_load_mission(&common, &t->mission)) != 0) {
		free(t);
		return rc;
	}
	t->mission_name = common.mission;
	t->det_track = bmc_track_alloc();
	for (k = 0; k < BMC_TUI_EXTREMES; k++) {
		t->ext_track[k] = bmc_track_alloc();
		t->ext_member[k] = -1;
	}
	t->map.autofit = 1;
	if (t->det_track == NULL || t->ext_track[BMC_TUI_EXTREMES - 1] == NULL) {
		fprintf(stderr, "balloonmc: out of memory.\n");
		status = 1;
		goto done;
	}

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);

	setlocale(LC_ALL, "");
	stderr_to_log(t);
	if (initscr() == NULL) {
		stderr_restore(t);
		fprintf(stderr, "balloonmc: cannot initialise the terminal (TERM=%s).\n",
			getenv("TERM") != NULL ? getenv("TERM") : "");
		status = 2;
		goto done;
	}
	cbreak();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	timeout(50);
	bmc_tui_colors_init();
	resize_all(t);

	/* Show the screen, then read the weather and design the envelope. */
	bmc_tui_message(t, BMC_ROLE_NORMAL, "Reading the weather...");
	draw_all(t);
	if (bmc_tui_prepare(t) == 0)
		bmc_tui_message(t, BMC_ROLE_NORMAL, "Ready: press r to run %d members, ? for help.",
				t->mission.uncertainty.members);
	t->dirty = 1;

	while (!quit) {
		int ch, flags;

		if (got_signal)
			break;
		if (t->thread_live && atomic_load_explicit(&t->job.finished, memory_order_acquire))
			job_reap(t);
		if (t->thread_live) {
			double now = bmc_tui_now();

			if (now - last_progress >= 0.1) {
				last_progress = now;
				if (t->job.kind == BMC_JOB_RUN && now - t->st_time >= 0.25)
					collect_landed(t, 0);
				t->dirty = 1;
			}
		}
		if (t->dirty)
			draw_all(t);
		ch = getch();
		if (ch == ERR)
			continue;
		flags = handle_key(t, ch);
		/* Take every key already typed before drawing again. */
		if (flags & BMC_TUI_QUIT)
			quit = 1;
		if (flags & BMC_TUI_RERUN)
			job_start(t, BMC_JOB_RUN);
		if (flags & BMC_TUI_SENS)
			job_start(t, BMC_JOB_SENS);
		if (flags & (BMC_TUI_REDRAW | BMC_TUI_HANDLED | BMC_TUI_RERUN | BMC_TUI_SENS))
			t->dirty = 1;
	}
	job_cancel_and_wait(t);
	endwin();
	stderr_restore(t);
	if (got_signal) {
		fprintf(stderr, "balloonmc: interrupted.\n");
		status = 128 + got_signal;
	}
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
done:
	bmc_track_free(t->det_track);
	for (k = 0; k < BMC_TUI_EXTREMES; k++)
		bmc_track_free(t->ext_track[k]);
	bmc_weather_free(t->wx);
	free(t->wx_warning);
	free(t->members);
	free(t->land);
	free(t->job.cause);
	free(t);
	return status;
}
