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

/* What the loop made of its input, as " name=value" pairs after
 * "it2nav: counters:", without the end of the line: the binding may add
 * its own (docs/design.md, "Bad input"). */
void run_app_counters(FILE *to, const struct it2_app *app);

#endif /* IT2NAV_RUN_APP_H */
