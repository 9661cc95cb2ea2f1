#include "config.h"

#include <stdio.h>

#include "cli.h"

int
bmc_cmd_sensitivity(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	bmc_cli_error("sensitivity", "this command is not built yet.");
	return 2;
}
