/* it2nav: dispatch to the command named by the first argument (cli.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"

struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *synopsis;
    const char *summary;
};

#define CLI_ENTRY(name, synopsis, summary) \
    { #name, cmd_##name, synopsis, summary },
static const struct cli_command cli_commands[] = { CLI_COMMANDS(CLI_ENTRY) };
#undef CLI_ENTRY

#define CLI_N (sizeof cli_commands / sizeof cli_commands[0])

static void cli_usage(FILE *f)
{
    fputs("usage: it2nav <command> [options]\n\ncommands:\n", f);
    for (size_t i = 0; i < CLI_N; i++) {
        fprintf(f, "  %s %s\n      %s\n", cli_commands[i].name,
                cli_commands[i].synopsis, cli_commands[i].summary);
    }
    fputs("\n`it2nav <command> --help` describes a command.\n", f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        cli_usage(stdout);
        return 0;
    }
    for (size_t i = 0; i < CLI_N; i++) {
        if (strcmp(argv[1], cli_commands[i].name) == 0) {
            return cli_commands[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "it2nav: unknown command '%s'\n", argv[1]);
    cli_usage(stderr);
    return 2;
}
