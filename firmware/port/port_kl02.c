/*
 * port_kl02.c - gnp_port.h for the robot target: an NXP Kinetis KL02
 * (MKL02Z32VFM4, Cortex-M0+, 32 KB flash, 4 KB SRAM) on a Khepera-style
 * controller board.  This is the one file a new board replaces.
 *
 * Register addresses and bit fields are those of the KL02 reference manual
 * (KL02P32M48SF0RM: SIM, ADC, TPM, PORT, GPIO chapters) and the ARMv6-M
 * SysTick.  The board wiring (which ADC channel reads which IR sensor, which
 * pins drive the H-bridges and the LED) is the table below: check it
 * against the board's schematic.  This file is compiled and linked by
 * `make firmware` but has not run on hardware here; the emulator images
 * run everything else of the robot image (gnp_control, the core, the
 * genome) under QEMU.
 *
 * Clocks: the reset default (FLL-engaged internal, core 20.97 MHz, bus
 * 10.49 MHz) is kept: the controller needs about 2k instructions per 100 ms.
 * Sensors: each IR front end delivers a proximity voltage (higher = nearer)
 * read by ADC0 in 10-bit mode, which is the core's 0..1023 directly.
 * Wheels: one H-bridge per motor, two TPM PWM channels each (forward,
 * reverse) at 20 kHz; duty = |speed| / 10.  Open loop: a speed controller on
 * the wheel encoders would sit here.
 */
#include <stddef.h>
#include <stdint.h>

#include "gnp_port.h"

#define REG(addr) (*(volatile uint32_t *)(addr))

/* SIM: clock gating, TPM clock source, watchdog (COP). */
#define SIM_SOPT2 REG(0x40048004u)
#define SIM_SCGC5 REG(0x40048038u)
#define SIM_SCGC6 REG(0x4004803Cu)
#define SIM_COPC REG(0x40048100u)
#define SIM_SCGC5_PORTA (1u << 9)
#define SIM_SCGC5_PORTB (1u << 10)
#define SIM_SCGC6_TPM0 (1u << 24)
#define SIM_SCGC6_TPM1 (1u << 25)
#define SIM_SCGC6_ADC0 (1u << 27)
#define SIM_SOPT2_TPMSRC_FLL (1u << 24)

/* ADC0 */
#define ADC0_SC1A REG(0x4003B000u)
#define ADC0_CFG1 REG(0x4003B008u)
#define ADC0_RA REG(0x4003B010u)
#define ADC_SC1_COCO (1u << 7)
#define ADC_CFG1_10BIT ((1u << 5) | (2u << 2)) /* ADIV /2, MODE 10-bit, bus clock */

/* TPM0 / TPM1: SC, MOD, channel n status/control and value. */
#define TPM0_BASE 0x40038000u
#define TPM1_BASE 0x40039000u
#define TPM_SC(b) REG((b) + 0x00u)
#define TPM_MOD(b) REG((b) + 0x08u)
#define TPM_CSC(b, n) REG((b) + 0x0Cu + 8u * (n))
#define TPM_CV(b, n) REG((b) + 0x10u + 8u * (n))
#define TPM_SC_CMOD_CLK (1u << 3)
#define TPM_CSC_PWM ((1u << 5) | (1u << 3)) /* MSB | ELSB: edge-aligned, high-true */
#define PWM_MOD 1048u                        /* 20.97 MHz / 1049 = 20 kHz */

/* PORTx pin control (MUX bits 10:8) and GPIO. */
#define PORTA_PCR(n) REG(0x40049000u + 4u * (n))
#define PORTB_PCR(n) REG(0x4004A000u + 4u * (n))
#define PCR_MUX(m) ((uint32_t)(m) << 8)
#define GPIOB_PSOR REG(0x400FF044u)
#define GPIOB_PCOR REG(0x400FF048u)
#define GPIOB_PDDR REG(0x400FF054u)

/* SysTick (ARMv6-M): 100 ms at the 20.97 MHz core clock. */
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)
#define SYST_CSR_ENABLE_CPU 5u
#define SYST_CSR_COUNTFLAG (1u << 16)
#define CORE_HZ 20971520u
#define TICK_RELOAD (CORE_HZ / 1000u * GNP_PORT_TICK_MS - 1u)
#if TICK_RELOAD > 0xFFFFFFu
#error "SysTick is 24 bits: the control tick does not fit at this core clock"
#endif

/* ---- board wiring ------------------------------------------------------ */

/* ADC0 channel of IR sensor s0..s7 (Khepera order, gnp_config.h). */
static const uint8_t sensor_channel[GNP_SENSORS] = {0, 1, 2, 3, 4, 5, 6, 7};
/* H-bridge inputs: right motor on TPM0 CH0 (forward) / CH1 (reverse), left
 * motor on TPM1 CH0 / CH1; the pins below are muxed to those channels. */
#define PIN_TPM0_CH0 9u  /* PTB9,  ALT2 */
#define PIN_TPM0_CH1 8u  /* PTB8,  ALT2 */
#define PIN_TPM1_CH0 13u /* PTB13, ALT2 */
#define PIN_TPM1_CH1 5u  /* PTB5,  ALT2 */
#define PIN_MUX_TPM 2u
#define PIN_LED 10u /* PTB10, GPIO, active high: fault blink code */

/* The agent's seed: fixed, so a robot's run can be replayed. */
#ifndef GNP_ROBOT_SEED
#define GNP_ROBOT_SEED 1u
#endif

/* ------------------------------------------------------------------------ */

uint32_t gnp_port_seed(void)
{
    return GNP_ROBOT_SEED;
}

void gnp_port_init(void)
{
    /* The COP watchdog is on after reset and would reset the part after
     * about 1 s; the control loop is the only task, so it is turned off. */
    SIM_COPC = 0u;

    SIM_SCGC5 |= SIM_SCGC5_PORTA | SIM_SCGC5_PORTB;
    SIM_SCGC6 |= SIM_SCGC6_TPM0 | SIM_SCGC6_TPM1 | SIM_SCGC6_ADC0;
    SIM_SOPT2 = (SIM_SOPT2 & ~(3u << 24)) | SIM_SOPT2_TPMSRC_FLL;

    ADC0_CFG1 = ADC_CFG1_10BIT; /* ADC pins are analog by default (MUX 0) */

    PORTB_PCR(PIN_TPM0_CH0) = PCR_MUX(PIN_MUX_TPM);
    PORTB_PCR(PIN_TPM0_CH1) = PCR_MUX(PIN_MUX_TPM);
    PORTB_PCR(PIN_TPM1_CH0) = PCR_MUX(PIN_MUX_TPM);
    PORTB_PCR(PIN_TPM1_CH1) = PCR_MUX(PIN_MUX_TPM);
    TPM_MOD(TPM0_BASE) = PWM_MOD;
    TPM_MOD(TPM1_BASE) = PWM_MOD;
    TPM_CSC(TPM0_BASE, 0) = TPM_CSC_PWM;
    TPM_CSC(TPM0_BASE, 1) = TPM_CSC_PWM;
    TPM_CSC(TPM1_BASE, 0) = TPM_CSC_PWM;
    TPM_CSC(TPM1_BASE, 1) = TPM_CSC_PWM;
    {
        gnp_wheels_t stop = {0, 0};
        gnp_port_set_wheels(stop);
    }
    TPM_SC(TPM0_BASE) = TPM_SC_CMOD_CLK;
    TPM_SC(TPM1_BASE) = TPM_SC_CMOD_CLK;

    PORTB_PCR(PIN_LED) = PCR_MUX(1);
    GPIOB_PCOR = 1u << PIN_LED;
    GPIOB_PDDR |= 1u << PIN_LED;

    SYST_RVR = TICK_RELOAD;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE_CPU;
}

void gnp_port_wait_tick(void)
{
    /* COUNTFLAG is set when the counter wraps and cleared by this read, so
     * ticks stay on a fixed 100 ms grid whatever the step took. */
    while ((SYST_CSR & SYST_CSR_COUNTFLAG) == 0u) {
    }
}

void gnp_port_read_sensors(uint16_t sensors[GNP_SENSORS])
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        ADC0_SC1A = sensor_channel[k]; /* software trigger, no interrupt */
        while ((ADC0_SC1A & ADC_SC1_COCO) == 0u) {
        }
        sensors[k] = (uint16_t)(ADC0_RA & 0x3FFu);
    }
}

static void drive(uint32_t tpm, int speed)
{
    int s = speed > GNP_SPEED_MAX ? GNP_SPEED_MAX : (speed < -GNP_SPEED_MAX ? -GNP_SPEED_MAX : speed);
    uint32_t duty = (uint32_t)(s < 0 ? -s : s) * (PWM_MOD + 1u) / (uint32_t)GNP_SPEED_MAX;
    /* One channel pulses, the other stays low: never both sides on. */
    TPM_CV(tpm, 0) = s > 0 ? duty : 0u;
    TPM_CV(tpm, 1) = s < 0 ? duty : 0u;
}

void gnp_port_set_wheels(gnp_wheels_t wheels)
{
    drive(TPM0_BASE, wheels.right);
    drive(TPM1_BASE, wheels.left);
}

void gnp_port_fault(const gnp_fault_t *fault)
{
    gnp_wheels_t stop = {0, 0};
    /* A CPU exception blinks 15 times; a rejected genome its status. */
    unsigned blinks = fault == NULL ? 15u : (unsigned)fault->status;
    gnp_port_set_wheels(stop);
    for (;;) {
        unsigned k;
        for (k = 0; k < 2u * blinks; k++) {
            if ((k & 1u) == 0u) {
                GPIOB_PSOR = 1u << PIN_LED;
            } else {
                GPIOB_PCOR = 1u << PIN_LED;
            }
            gnp_port_wait_tick();
            gnp_port_wait_tick();
        }
        for (k = 0; k < 20u; k++) {
            gnp_port_wait_tick();
        }
    }
}

/* Kinetis flash configuration field (0x400-0x40F, read at reset): backdoor
 * key and FPROT all ones (no key, no protection), FSEC 0xFE (unsecured:
 * the debugger keeps access), FOPT / FEPROT / FDPROT at their erased
 * defaults.  A wrong FSEC here locks the part. */
__attribute__((section(".flash_config"), used)) const uint8_t gnp_kl02_flash_config[16] = {
    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0xFF, 0xFF, 0xFF};
