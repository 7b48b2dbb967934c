/* gnp_sizes.c - prints the RAM the core needs for the configured genome
 * (make sizes; run by make test). */
#include <stdio.h>

#include "gnp/gnp_agent.h"

int main(void)
{
    printf("agent state (gnp_agent_t): %zu bytes RAM for %d nodes, m=%d, w=%d "
           "(Q tables %zu)\n",
           sizeof(gnp_agent_t), GNP_MAX_NODES, GNP_SUBNODES, GNP_CONNECTIONS,
           sizeof(((gnp_agent_t *)0)->q_sub) + sizeof(((gnp_agent_t *)0)->q_conn));
    printf("genome (gnp_genome_t): %zu bytes, const data (flash)\n", sizeof(gnp_genome_t));
    return 0;
}
