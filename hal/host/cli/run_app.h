/* What every host program that runs the firmware's loop does around it:
 * `it2nav run` over LCM and it2inproc in one process. */
#ifndef IT2NAV_RUN_APP_H
#define IT2NAV_RUN_APP_H

#include <stdio.h>

#include "app/it2_app.h"

/* Load (save = 0) or save the parameters from or to the file at path,
 * through hal.h's parameter calls. On failure one line on stderr, naming
 * who ("it2nav run"), the file and why; returns the firmware's error. */
int run_app_params(struct it2_app *app, const char *path, int save, const char *who);

/* run_app_params' load, silent: the firmware's result alone. */
int run_app_load(struct it2_app *app, const char *path);

/* What the loop made of its input, with the binding's own counters
 * (host: NULL/0 for none), on one line "it2nav: counters: name=value ..."
 * (docs/design.md, "Bad input"). A clean run moves only the frame and
 * update counts, so the line is printed only when another counter is
 * non-zero, or always if verbose. */
void run_app_counters(FILE *to, const struct it2_app *app, const char *const *host_names,
                      const uint32_t *host_values, unsigned n_host, int verbose);

#endif /* IT2NAV_RUN_APP_H */
