/* it2nav host command line: `it2nav <command> [options]`.
 *
 * A command is one line in CLI_COMMANDS and one file cmd_<name>.c that
 * defines `int cmd_<name>(int argc, char **argv)`: argv[0] is the command
 * name, the rest its arguments; it returns the process exit status (0 ok,
 * 1 failure, 2 usage error). */
#ifndef IT2NAV_CLI_H
#define IT2NAV_CLI_H

/* X(name, synopsis, summary) for every command. */
#define CLI_COMMANDS(X)                                                     \
    X(km, "[--algo km|ekm|eiasc]",                                          \
      "interval centroid y_l y_r of each case read from standard input") \
    X(run, "[--lcm URL] [--algo it2fnn-q|fnn-q|fnn-q81|bp-q|stream-q] [--seed N] ...", \
      "the controller: the firmware's control loop over LCM")              \
    X(config, "[--wire] [run options]",                                     \
      "the resolved settings of a run with these options, as JSON")

#define CLI_DECLARE(name, synopsis, summary) \
    int cmd_##name(int argc, char **argv);
CLI_COMMANDS(CLI_DECLARE)
#undef CLI_DECLARE

#endif /* IT2NAV_CLI_H */
