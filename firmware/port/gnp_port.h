/*
 * gnp_port.h - everything the robot's control loop needs from a board, and
 * nothing more.  A board port is one file implementing these functions
 * (port_kl02.c is the Khepera-style robot target; port_semihost.c runs the
 * same robot firmware in QEMU on a recorded episode); robot_main.c, the
 * core and the genome are the same on every board.
 *
 *   init -> loop { wait_tick; read_sensors; reward; step; set_wheels }
 *
 * Units are the core's: sensors 0..1023 (larger values read as 1023),
 * wheel speeds -10..+10 speed units (1 unit = 8 mm/s, DESIGN.md).
 * The tick is polled, not an interrupt: the control loop is the only thing
 * running, so nothing needs a mutable global or an interrupt stack.
 */
#ifndef GNP_PORT_H
#define GNP_PORT_H

#include <stdint.h>

#include "gnp/gnp_agent.h"
#include "gnp/gnp_config.h"
#include "gnp/gnp_genome.h"

/* One GNP time step = one robot step (DESIGN.md). */
#define GNP_PORT_TICK_MS 100u

/* Clocks, watchdog, pins, ADC, PWM and the tick timer; wheels stopped. */
void gnp_port_init(void);

/* Block until the next control tick, GNP_PORT_TICK_MS after the previous
 * one (a late step does not shift the later ticks). */
void gnp_port_wait_tick(void);

/* The agent's PRNG seed for this run (a constant, or hardware noise for a
 * different stream at every power-up). */
uint32_t gnp_port_seed(void);

/* Sample the 8 IR proximity sensors, s0..s7 in the Khepera's order. */
void gnp_port_read_sensors(uint16_t sensors[GNP_SENSORS]);

/* Drive the wheels; values outside -10..10 are clamped by the port. */
void gnp_port_set_wheels(gnp_wheels_t wheels);

/* An unrecoverable fault: stop the wheels, report it the way the board can
 * (blink code, debugger halt) and never run the controller again.  fault
 * is the genome check that failed, or NULL for a CPU exception. */
void gnp_port_fault(const gnp_fault_t *fault) __attribute__((noreturn));

/* What every exception vector but reset calls (gnp_startup.c); each image
 * defines it (robot: gnp_port_fault(NULL); emulator: exit with a code). */
void gnp_fault_handler(void) __attribute__((noreturn));

#endif /* GNP_PORT_H */
