/* cli: the tvcert verbs.  Each takes the argv after the verb name (argv[0] = "tvcert VERB") and returns
 * the process exit status: 0 ok, 1 failed check / failed cases / changes, 2 bad input (DESIGN.md §3). */
#ifndef TV_CLI_H
#define TV_CLI_H

#define TV_VERSION "0.1.0"

int cli_check(int argc, char **argv);
int cli_modes(int argc, char **argv);

#endif
