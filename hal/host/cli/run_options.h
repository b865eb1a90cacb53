/* The command line of a run, shared by `it2nav run` and `it2nav config`:
 * the firmware's options table (app/it2_options.h) plus the host's own
 * (LCM URL, parameter files, the run's key). */
#ifndef IT2NAV_RUN_OPTIONS_H
#define IT2NAV_RUN_OPTIONS_H

#include <stdio.h>

#include "app/it2_setup.h"

struct run_opts {
    const char *lcm_url;      /* NULL: LCM's default */
    const char *params_in;    /* start from these parameters */
    const char *params_out;   /* save the parameters here at the end */
    int wire;                 /* `config --wire`: the CONFIG payload in hex */
    const char *key_file;     /* `run --key-file`: the run's key */
    int insecure;             /* `run --insecure`: no key */
    int verbose;              /* `--verbose`: the counters line even on a clean run */
    struct it2_run_cfg run;   /* what the firmware is given, unchanged */
};

/* Parse argv (argv[0] the command) into o. `extra` names the host options
 * the command takes, as "lcm,params-in,params-out,wire,key-file,insecure". Returns 0, 1 after
 * --help (usage printed to stdout), or -1 after one error line on stderr
 * naming the option and why. */
int run_opts_parse(int argc, char **argv, const char *extra, struct run_opts *o);

/* The options table as a JSON list of {"name", "metavar", "takes_value",
 * "help"}: what tools/experiment passes on to `it2nav run`. */
void run_opts_list(FILE *to);

/* The usage of a command taking the table's options and `extra`. */
void run_opts_usage(FILE *to, const char *command, const char *extra);

/* The resolved settings of cfg as one JSON object: every field of the
 * table by its config key, and the compile-time constants the run uses
 * (network shapes, initial sets, rates, type reducer, robot). One line,
 * keys in a fixed order, floats as the shortest text that reads back as
 * the same float: the same settings always print the same bytes. */
void run_cfg_print_json(FILE *to, const struct it2_run_cfg *cfg);

#endif /* IT2NAV_RUN_OPTIONS_H */
