/*
 * io_export.h - a genome as a generated C header that the firmware compiles
 * in as const data (genomes/<name>.h by default; docs/genome-format.md).
 *
 * The header's first line says it is generated and carries the metadata
 * (format version, name, seed, generation, fitness, case, checksum).  It
 *
 *   - fails the build with #error unless the build's GNP_GENOME_FORMAT_VERSION,
 *     GNP_SUBNODES, GNP_CONNECTIONS and GNP_BRANCHES equal the genome's and
 *     GNP_MAX_NODES holds its nodes (C99 has no _Static_assert: #if/#error);
 *   - defines  const gnp_genome_t gnp_exported_genome  with the checksum
 *     filled in, so the firmware checks it at boot with gnp_genome_verify();
 *     define GNP_EXPORTED_GENOME_DECLARE_ONLY before including it to get
 *     only the declaration (for a second C file of the same firmware);
 *   - defines integer metadata macros (no floating point on the robot):
 *     GNP_EXPORTED_NAME, _CASE (strings), _FORMAT_VERSION, _SEED (uint64),
 *     _GENERATION (uint32), _HAS_FITNESS (0/1), _FITNESS_PPM (int32,
 *     fitness x 10^6 rounded), _N_NODES, _CHECKSUM (uint32);
 *   - includes only "gnp/gnp_genome.h", has an include guard named after the
 *     genome and errors out if a second exported header is included in the
 *     same file; clean under -std=c99 -pedantic -Wall -Wextra -Wconversion.
 */
#ifndef IO_EXPORT_H
#define IO_EXPORT_H

#include <stddef.h>

#include "gnp/gnp_genome.h"
#include "io/io_genome.h"

/* The fixed name the firmware refers to. */
#define IO_EXPORT_SYMBOL "gnp_exported_genome"

/* The header text (free() it) or NULL with err set: g must validate,
 * meta's name becomes GNP_EXPORTED_NAME (meta NULL: the defaults).  source
 * (may be NULL) names the genome file in the first line. */
char *io_export_header_text(const gnp_genome_t *g, const io_genome_meta_t *meta,
                            const char *source, char *err, size_t err_len);

/* The same, written atomically to path (temp file + rename). */
int io_export_header(const char *path, const gnp_genome_t *g, const io_genome_meta_t *meta,
                     const char *source, char *err, size_t err_len);

#endif /* IO_EXPORT_H */
