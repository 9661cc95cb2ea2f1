#include "config.h"

#include <stdio.h>

#include "cli.h"

int
bmc_cmd_run(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	bmc_cli_error("run", "this command is not built yet.");
	return 2;
}
