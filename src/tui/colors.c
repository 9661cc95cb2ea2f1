/* Semantic colour roles: a colour table, a monochrome table, and NO_COLOR. */
#include "config.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "tui.h"

struct role_style {
	short fg, bg;
	attr_t color_attr;   /* added to the colour pair */
	attr_t mono_attr;    /* used alone without colour */
};

/* -1 is the terminal's default colour (use_default_colors). */
static const struct role_style styles[BMC_ROLE_COUNT] = {
	[BMC_ROLE_NORMAL] = { -1, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_TITLE] = { COLOR_BLACK, COLOR_CYAN, A_NORMAL, A_REVERSE },
	[BMC_ROLE_TAB] = { COLOR_BLACK, COLOR_CYAN, A_NORMAL, A_REVERSE },
	[BMC_ROLE_TAB_ACTIVE] = { COLOR_WHITE, COLOR_BLUE, A_BOLD, A_BOLD },
	[BMC_ROLE_STATUS] = { COLOR_WHITE, COLOR_BLUE, A_NORMAL, A_REVERSE },
	[BMC_ROLE_STALE] = { COLOR_BLACK, COLOR_YELLOW, A_BOLD, A_BOLD | A_UNDERLINE },
	[BMC_ROLE_ERROR] = { COLOR_RED, -1, A_BOLD, A_BOLD },
	[BMC_ROLE_OK] = { COLOR_GREEN, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_AXIS] = { COLOR_CYAN, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_LABEL] = { -1, -1, A_BOLD, A_BOLD },
	[BMC_ROLE_SEA] = { COLOR_BLUE, -1, A_DIM, A_DIM },
	[BMC_ROLE_LAND] = { COLOR_GREEN, -1, A_NORMAL, A_DIM },
	[BMC_ROLE_DENSITY_LOW] = { COLOR_CYAN, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_DENSITY_MID] = { COLOR_YELLOW, -1, A_BOLD, A_NORMAL },
	[BMC_ROLE_DENSITY_HIGH] = { COLOR_RED, -1, A_BOLD, A_BOLD },
	[BMC_ROLE_LAUNCH] = { COLOR_GREEN, -1, A_BOLD | A_REVERSE, A_BOLD | A_REVERSE },
	[BMC_ROLE_DETERMINISTIC] = { COLOR_MAGENTA, -1, A_BOLD | A_REVERSE, A_BOLD | A_REVERSE },
	[BMC_ROLE_MEAN] = { COLOR_WHITE, -1, A_BOLD | A_REVERSE, A_BOLD | A_REVERSE },
	[BMC_ROLE_ELLIPSE] = { COLOR_MAGENTA, -1, A_BOLD, A_BOLD },
	[BMC_ROLE_ZONE] = { COLOR_RED, -1, A_NORMAL, A_UNDERLINE },
	[BMC_ROLE_BAR] = { COLOR_BLACK, COLOR_GREEN, A_NORMAL, A_REVERSE },
	[BMC_ROLE_BAR_EMPTY] = { -1, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_SELECT] = { COLOR_BLACK, COLOR_CYAN, A_NORMAL, A_REVERSE },
	[BMC_ROLE_EDIT] = { COLOR_BLACK, COLOR_YELLOW, A_NORMAL, A_REVERSE | A_UNDERLINE },
	[BMC_ROLE_HELP] = { COLOR_WHITE, COLOR_BLACK, A_NORMAL, A_NORMAL },
	[BMC_ROLE_SERIES0] = { COLOR_WHITE, -1, A_BOLD, A_BOLD },
	[BMC_ROLE_SERIES1] = { COLOR_RED, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_SERIES2] = { COLOR_GREEN, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_SERIES3] = { COLOR_YELLOW, -1, A_NORMAL, A_NORMAL },
	[BMC_ROLE_SERIES4] = { COLOR_CYAN, -1, A_NORMAL, A_NORMAL },
};

static int use_color;
static attr_t role_attr[BMC_ROLE_COUNT];

/* Colour when the terminal has it and NO_COLOR is unset or empty (no-color.org); else monochrome. */
void
bmc_tui_colors_init(void)
{
	const char *nc = getenv("NO_COLOR");
	int i;

	use_color = has_colors() && (nc == NULL || nc[0] == '\0');
	if (use_color && start_color() == ERR)
		use_color = 0;
	if (use_color) {
		use_default_colors();
		if (COLOR_PAIRS < BMC_ROLE_COUNT + 1)
			use_color = 0;
	}
	for (i = 0; i < BMC_ROLE_COUNT; i++) {
		if (use_color) {
			init_pair((short)(i + 1), styles[i].fg, styles[i].bg);
			role_attr[i] = COLOR_PAIR(i + 1) | styles[i].color_attr;
		} else {
			role_attr[i] = styles[i].mono_attr;
		}
	}
}

int
bmc_tui_colors_mono(void)
{
	return !use_color;
}

attr_t
bmc_tui_attr(int role)
{
	if (role < 0 || role >= BMC_ROLE_COUNT)
		return A_NORMAL;
	return role_attr[role];
}

void
bmc_tui_fill(int y, int x, int h, int w, int role)
{
	int i, j;

	attrset(bmc_tui_attr(role));
	for (i = 0; i < h; i++) {
		move(y + i, x);
		for (j = 0; j < w; j++)
			addch(' ');
	}
	attrset(A_NORMAL);
}

void
bmc_tui_put(int y, int x, int w, int role, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;

	if (w <= 0 || y < 0 || y >= LINES || x >= COLS)
		return;
	if (x + w > COLS)
		w = COLS - x;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	attrset(bmc_tui_attr(role));
	mvaddnstr(y, x, buf, w);
	attrset(A_NORMAL);
}
