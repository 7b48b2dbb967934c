/* gnp_replay.c - trace replay through the control step (see gnp_replay.h). */
#include "gnp_replay.h"

#include <stddef.h>

const char *gnp_replay_status_name(gnp_replay_status_t st)
{
    /* ORDER REPLAY */
    static const char replay_status_names[GNP_REPLAY_STATUS_COUNT][48] = {
        "ok",
        "I/O error or truncated trace",
        "invalid trace",
        "trace recorded for another genome",
        "genome rejected at boot, wheels stopped",
    };
    if ((unsigned)st >= (unsigned)GNP_REPLAY_STATUS_COUNT) {
        return "unknown replay status";
    }
    return replay_status_names[st];
}

static gnp_wheels_t metered_step(gnp_control_t *ctl, gnp_replay_meter_t *meter,
                                 const gnp_trace_step_t *s)
{
    uint32_t t0;
    uint32_t t1;
    uint32_t used;
    gnp_wheels_t w;
    if (meter == NULL) {
        return gnp_control_step(ctl, s->sensors, s->reward);
    }
    t0 = meter->clock();
    w = gnp_control_step(ctl, s->sensors, s->reward);
    t1 = meter->clock();
    used = (t1 - t0) & meter->mask;
    used = (used > meter->overhead) ? (used - meter->overhead) : 0u;
    meter->sum += used;
    meter->max = (used > meter->max) ? used : meter->max;
    meter->min = ((meter->steps == 0u) || (used < meter->min)) ? used : meter->min;
    meter->steps++;
    return w;
}

gnp_replay_status_t gnp_replay_run(const gnp_genome_t *genome, const gnp_replay_io_t *io,
                                   gnp_control_t *ctl, gnp_replay_meter_t *meter,
                                   gnp_trace_header_t *header, gnp_trace_error_t *trace_error)
{
    uint8_t buf[(GNP_RESULT_NODE_BYTES > GNP_TRACE_HEADER_BYTES) ? GNP_RESULT_NODE_BYTES
                                                                 : GNP_TRACE_HEADER_BYTES];
    gnp_trace_header_t h;
    gnp_trace_error_t terr;
    uint32_t k;
    bool running;

    if (io->read(io->ctx, buf, GNP_TRACE_HEADER_BYTES) != 0) {
        return GNP_REPLAY_ERR_IO;
    }
    terr = gnp_trace_decode_header(buf, &h);
    if (trace_error != NULL) {
        *trace_error = terr;
    }
    if (header != NULL) {
        *header = h;
    }
    if (terr != GNP_TRACE_OK) {
        return GNP_REPLAY_ERR_TRACE;
    }
    /* The file must hold exactly n_steps records; the bound also keeps the
     * product from overflowing. */
    if ((io->trace_bytes >= 0) &&
        ((h.n_steps > (uint32_t)(INT32_MAX / GNP_TRACE_STEP_BYTES)) ||
         ((uint32_t)io->trace_bytes != (GNP_TRACE_HEADER_BYTES + (h.n_steps * GNP_TRACE_STEP_BYTES))))) {
        if (trace_error != NULL) {
            *trace_error = GNP_TRACE_ERR_HEADER_SIZE;
        }
        return GNP_REPLAY_ERR_TRACE;
    }

    /* The robot's boot check comes first: a corrupted genome is reported as
     * such whatever trace is offered. */
    running = gnp_control_boot(ctl, genome, &h.learn, h.seed) == GNP_OK;
    if (running && (gnp_rom_u32(&genome->checksum) != h.genome_checksum)) {
        return GNP_REPLAY_ERR_GENOME_ID;
    }
    gnp_result_encode_header(buf, ctl->status, h.genome_checksum, h.n_steps,
                             running ? gnp_rom_u16(&genome->n_nodes) : 0u);
    if (io->write(io->ctx, buf, GNP_RESULT_HEADER_BYTES) != 0) {
        return GNP_REPLAY_ERR_IO;
    }
    for (k = 0; k < h.n_steps; k++) {
        gnp_trace_step_t s;
        if (io->read(io->ctx, buf, GNP_TRACE_STEP_BYTES) != 0) {
            return GNP_REPLAY_ERR_IO;
        }
        gnp_trace_decode_step(buf, &s);
        gnp_result_encode_wheels(buf, metered_step(ctl, meter, &s));
        if (io->write(io->ctx, buf, GNP_RESULT_STEP_BYTES) != 0) {
            return GNP_REPLAY_ERR_IO;
        }
    }
    if (!running) {
        return GNP_REPLAY_GENOME_REJECTED;
    }
    for (k = 0; k < gnp_rom_u16(&genome->n_nodes); k++) {
        gnp_result_encode_node(buf, &ctl->agent, (unsigned)k);
        if (io->write(io->ctx, buf, GNP_RESULT_NODE_BYTES) != 0) {
            return GNP_REPLAY_ERR_IO;
        }
    }
    gnp_result_encode_tail(buf, &ctl->agent);
    if (io->write(io->ctx, buf, GNP_RESULT_TAIL_BYTES) != 0) {
        return GNP_REPLAY_ERR_IO;
    }
    return GNP_REPLAY_OK;
}
