/*
 * gnp_genome_select.h - compiles the chosen exported genome into the image.
 * The Makefile passes -DGNP_GENOME_HEADER='"genomes/<name>.h"' (GENOME=<name>,
 * default trained); that header (host_sim/io/io_export.h writes it) defines
 * the genome as const data, which lands in flash.
 */
#ifndef GNP_GENOME_SELECT_H
#define GNP_GENOME_SELECT_H

#ifndef GNP_GENOME_HEADER
#error "define GNP_GENOME_HEADER, e.g. -DGNP_GENOME_HEADER='\"genomes/trained.h\"'"
#endif
#include GNP_GENOME_HEADER

#define GNP_GENOME gnp_exported_genome

#endif /* GNP_GENOME_SELECT_H */
