/* cli_engine: `tvcert check` and `tvcert modes` (being written) */
#include "cli.h"

#include <stdio.h>

int cli_check(int argc, char **argv)
{
    (void)argc;
    fprintf(stderr, "%s: not available yet\n", argv[0]);
    return 2;
}

int cli_modes(int argc, char **argv)
{
    (void)argc;
    fprintf(stderr, "%s: not available yet\n", argv[0]);
    return 2;
}
