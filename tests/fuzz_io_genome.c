/* fuzz_io_genome.c - libFuzzer harness for the genome file reader
 * (`make B=... fuzz-io-genome`, needs clang).  Any input must either be
 * rejected with a message naming its source or load as a genome that
 * verifies and saves back to text that loads as the same genome. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_genome.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static gnp_genome_t g, back;
    io_genome_meta_t m, mb;
    char err[512];
    char *text;
    io_genome_meta_init(&m);
    io_genome_meta_init(&mb);
    if (io_genome_from_json((const char *)data, size, "fuzz", &g, &m, err, sizeof err) != 0) {
        if (strncmp(err, "fuzz", 4) != 0) {
            abort();
        }
        return 0;
    }
    if (gnp_genome_verify(&g, NULL) != GNP_OK) {
        abort();
    }
    text = io_genome_to_json(&g, &m, err, sizeof err);
    if (text == NULL ||
        io_genome_from_json(text, strlen(text), "again", &back, &mb, err, sizeof err) != 0 ||
        memcmp(&g, &back, sizeof g) != 0) {
        abort();
    }
    free(text);
    io_genome_meta_free(&m);
    io_genome_meta_free(&mb);
    return 0;
}
