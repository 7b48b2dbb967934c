/* cli_method.c - the learning methods' names, shared by the commands that
 * run agents (gnp run, gnp eval); see cli.h. */
#include <string.h>

#include "cli/cli.h"
#include "gnp/gnp_agent.h"

int cli_method_parse(const char *name, uint8_t *fixed_stages, bool *learning)
{
    if (strcmp(name, "tsrl") == 0) {
        *fixed_stages = 0;
        *learning = true;
    } else if (strcmp(name, "rl") == 0) {
        *fixed_stages = GNP_FIX_CONNECTION;
        *learning = true;
    } else if (strcmp(name, "gnp") == 0) {
        *fixed_stages = GNP_FIX_SUBNODE | GNP_FIX_CONNECTION;
        *learning = false;
    } else {
        return -1;
    }
    return 0;
}
