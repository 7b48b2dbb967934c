/*
 * port_kl02.c - gnp_port.h for the robot target: an NXP Kinetis KL02
 * (MKL02Z32VFM4, Cortex-M0+, 32 KB flash, 4 KB SRAM, 32-pin QFN) on a
 * Khepera-style controller board.  This is the one file a new board
 * replaces (docs/porting.md walks through it).
 *
 * Fail-safe design (docs/porting.md, "Fault stop"):
 *   - the COP watchdog runs with a 256 ms timeout (2.5 ticks) and is
 *     serviced once per tick, in gnp_port_wait_tick(): a step that hangs
 *     anywhere (core, port, a peripheral) resets the part;
 *   - every poll is bounded: an ADC conversion that does not complete
 *     within ADC_POLL_LIMIT polls, or a tick that does not come within
 *     TICK_POLL_LIMIT polls, is a fault;
 *   - on any fault the wheels are stopped first (TPM clock gates switched on
 *     before the duty registers are written, then the four H-bridge inputs
 *     driven low as GPIO, whatever state the timers are in), then the LED
 *     blinks the fault code for ever, still servicing the watchdog: the
 *     robot stays stopped and says why until it is power-cycled.
 *   Fault codes (blinks, then a 2 s pause): 1-14 the genome check's
 *   gnp_status_t, 15 a CPU exception, 16 a sensor conversion that never
 *   completed, 17 a tick timer that stopped.
 *   The board must hold the H-bridge inputs low with pull-downs: during a
 *   watchdog reset and until gnp_port_init() the pins are not driven.
 *
 * Sources (the register addresses, bit fields and pin functions below):
 *   [RM]  KL02 reference manual KL02P32M48SF0RM, through NXP's CMSIS device
 *         header MKL02Z4.h for it (SIM, ADC, TPM, PORT, GPIO, NV blocks);
 *   [DS]  KL02 data sheet KL02P32M48SF0: "Two 2-channel Timer/PWM modules";
 *   [KSDK] NXP (Freescale) KSDK 1.3 board files for the FRDM-KL02Z,
 *         boards/frdmkl02z pin_mux.c (configure_tpm_pins: PTB11 TPM0_CH0,
 *         PTB10 TPM0_CH1, PTB7 TPM1_CH0, PTB13 TPM1_CH1, all ALT2;
 *         configure_uart_pins: UART0 on PTB1/PTB2) and board.h (LEDs PTB6
 *         red, PTB7 green, PTB10 blue, on when driven low);
 *         fsl_cop: service = 0x55 then 0xAA to SRVCOP; COPT 1/2/3 = 2^5,
 *         2^8, 2^10 cycles of the 1 kHz LPO; COPC is write-once.
 *   The pin functions of the 32-pin QFN (which ADC channel and which TPM
 *   channel each pin carries) agree between the KSDK files and two
 *   independent FRDM-KL02Z pin lists; the data sheet's own signal
 *   multiplexing table was not available here, so the ALT numbers of the
 *   TPM pins rest on NXP's pin_mux.c, and the board wiring (which sensor
 *   sits on which pin) must still be checked against the board's schematic.
 *   This file is compiled and linked by `make firmware` and tested on the
 *   host against a model of these registers (tests/test_port_kl02.c); it
 *   has not run on a KL02.
 *
 * Clocks: the reset default (FLL-engaged internal, core 20.97 MHz, bus
 * 10.49 MHz) is kept: the controller needs about 2k instructions per 100 ms.
 * Sensors: each IR front end delivers a proximity voltage (higher = nearer)
 * read by ADC0 in 10-bit mode, which is the core's 0..1023 directly.
 * Wheels: one H-bridge per motor, two TPM PWM channels each (forward,
 * reverse) at 20 kHz; duty = |speed| / 10.  Open loop: a speed controller on
 * the wheel encoders would sit here.
 *
 * Built with -DGNP_KL02_HOST_MODEL, every register access goes through
 * gnp_kl02_model_read() / gnp_kl02_model_write(), which the host test
 * defines: that is the only difference from the robot's build.
 */
#include <stddef.h>
#include <stdint.h>

#include "gnp_port.h"

#ifdef GNP_KL02_HOST_MODEL
uint32_t gnp_kl02_model_read(uint32_t addr);
void gnp_kl02_model_write(uint32_t addr, uint32_t value);
#define RD(addr) gnp_kl02_model_read(addr)
#define WR(addr, value) gnp_kl02_model_write((addr), (value))
#else
#define RD(addr) (*(volatile const uint32_t *)(addr))
#define WR(addr, value) (*(volatile uint32_t *)(addr) = (value))
#endif

/* SIM [RM]: clock gating, TPM clock source, COP watchdog. */
#define SIM_SOPT2 0x40048004u
#define SIM_SCGC5 0x40048038u
#define SIM_SCGC6 0x4004803Cu
#define SIM_COPC 0x40048100u
#define SIM_SRVCOP 0x40048104u
#define SIM_SCGC5_PORTA (1u << 9)
#define SIM_SCGC5_PORTB (1u << 10)
#define SIM_SCGC6_TPM0 (1u << 24)
#define SIM_SCGC6_TPM1 (1u << 25)
#define SIM_SCGC6_ADC0 (1u << 27)
#define SIM_SOPT2_TPMSRC_MASK (3u << 24)
#define SIM_SOPT2_TPMSRC_FLL (1u << 24)
/* COPT = 2: timeout after 2^8 LPO cycles = 256 ms; COPCLKS = 0 (LPO),
 * COPW = 0 (normal, not windowed: a service is accepted at any time). */
#define SIM_COPC_256MS (2u << 2)
#define COP_KEY1 0x55u
#define COP_KEY2 0xAAu

/* ADC0 [RM] */
#define ADC0_SC1A 0x4003B000u
#define ADC0_CFG1 0x4003B008u
#define ADC0_RA 0x4003B010u
#define ADC_SC1_COCO (1u << 7)
#define ADC_CFG1_10BIT ((1u << 5) | (2u << 2)) /* ADIV /2, MODE 10-bit, bus clock */

/* TPM0 / TPM1 [RM]: SC, MOD, channel n status/control and value; two
 * channels each [DS]. */
#define TPM0_BASE 0x40038000u
#define TPM1_BASE 0x40039000u
#define TPM_SC(b) ((b) + 0x00u)
#define TPM_MOD(b) ((b) + 0x08u)
#define TPM_CSC(b, n) ((b) + 0x0Cu + 8u * (n))
#define TPM_CV(b, n) ((b) + 0x10u + 8u * (n))
#define TPM_SC_CMOD_CLK (1u << 3)
#define TPM_CSC_PWM ((1u << 5) | (1u << 3)) /* MSB | ELSB: edge-aligned, high-true */
#define PWM_MOD 1048u                        /* 20.97 MHz / 1049 = 20 kHz */

/* PORTx pin control (MUX bits 10:8) and GPIO [RM]. */
#define PORTA_PCR(n) (0x40049000u + 4u * (n))
#define PORTB_PCR(n) (0x4004A000u + 4u * (n))
#define PCR_MUX(m) ((uint32_t)(m) << 8)
#define MUX_ANALOG 0u
#define MUX_GPIO 1u
#define MUX_TPM 2u
#define GPIOB_PSOR 0x400FF044u
#define GPIOB_PCOR 0x400FF048u
#define GPIOB_PDDR 0x400FF054u

/* SysTick (ARMv6-M): 100 ms at the 20.97 MHz core clock. */
#define SYST_CSR 0xE000E010u
#define SYST_RVR 0xE000E014u
#define SYST_CVR 0xE000E018u
#define SYST_CSR_ENABLE_CPU 5u
#define SYST_CSR_COUNTFLAG (1u << 16)
#define CORE_HZ 20971520u
#define TICK_RELOAD (CORE_HZ / 1000u * GNP_PORT_TICK_MS - 1u)
#if TICK_RELOAD > 0xFFFFFFu
#error "SysTick is 24 bits: the control tick does not fit at this core clock"
#endif

/*
 * Poll bounds.  One poll is at least a peripheral load, a test and a taken
 * branch: at least 5 core cycles on the Cortex-M0+, at most about 20 with
 * bus wait states.
 *   ADC: 4096 polls are at least 1 ms (20,480 cycles), 150 times a 10-bit
 *        conversion at ADCK = bus / 2 (about 7 us), and at most 4 ms, so a
 *        stalled conversion is caught well within the tick it started in.
 *   Tick: at least 1.5 ticks (a late step must not count as a stop).  At
 *        the slow end this is longer than the watchdog's 256 ms, so a dead
 *        tick timer usually ends in a watchdog reset instead: both stop the
 *        wheels.
 */
#define ADC_POLL_LIMIT 4096u
#define TICK_POLL_LIMIT (CORE_HZ / 1000u * GNP_PORT_TICK_MS * 3u / 2u / 5u)

/* Fault codes: blinks of the LED (see the top of the file). */
#define BLINKS_CPU_FAULT 15u
#define BLINKS_SENSOR_STALLED 16u
#define BLINKS_TICK_STALLED 17u
#define BLINK_PAUSE_TICKS 20u

/* ---- board wiring ------------------------------------------------------ */

typedef struct {
    uint8_t adc_channel; /* ADC0_SEn */
    uint8_t port_b;      /* 0: PTAn, 1: PTBn */
    uint8_t pin;
} gnp_kl02_pin_t;

/* IR sensor s0..s7 (Khepera order, gnp_config.h): ADC channel and the pin
 * carrying it ([KSDK] pin lists).  Channels SE4 / SE5 (PTB2 / PTB1) are left
 * to UART0, the FRDM-KL02Z's debug serial; SE8, SE9, SE13 (PTB11, PTB10,
 * PTB13) carry PWM; SE12 (PTA0) is SWD_CLK.  s1 on PTB5 is also NMI_b at
 * reset: the flash configuration below disables the NMI pin function. */
static const gnp_kl02_pin_t sensor_pin[GNP_SENSORS] = {
    {0, 0, 12}, /* s0: ADC0_SE0  PTA12 */
    {1, 1, 5},  /* s1: ADC0_SE1  PTB5 (NMI_b at reset) */
    {2, 0, 9},  /* s2: ADC0_SE2  PTA9 */
    {3, 0, 8},  /* s3: ADC0_SE3  PTA8 */
    {6, 1, 0},  /* s4: ADC0_SE6  PTB0 */
    {7, 0, 7},  /* s5: ADC0_SE7  PTA7 */
    {10, 1, 9}, /* s6: ADC0_SE10 PTB9 */
    {11, 1, 8}, /* s7: ADC0_SE11 PTB8 */
};

/* H-bridge inputs, channel 0 forward, channel 1 reverse ([KSDK]
 * configure_tpm_pins, all ALT2): right motor on TPM0, left on TPM1. */
#define PIN_RIGHT_FWD 11u /* PTB11 TPM0_CH0 */
#define PIN_RIGHT_REV 10u /* PTB10 TPM0_CH1 */
#define PIN_LEFT_FWD 7u   /* PTB7  TPM1_CH0 */
#define PIN_LEFT_REV 13u  /* PTB13 TPM1_CH1 */
#define PINS_BRIDGE ((1u << PIN_RIGHT_FWD) | (1u << PIN_RIGHT_REV) | (1u << PIN_LEFT_FWD) | (1u << PIN_LEFT_REV))
/* Status LED: PTB6 as GPIO, on when low (the FRDM-KL02Z's red LED). */
#define PIN_LED 6u

/* The agent's seed: fixed, so a robot's run can be replayed. */
#ifndef GNP_ROBOT_SEED
#define GNP_ROBOT_SEED 1u
#endif

/* ------------------------------------------------------------------------ */

static void set_bits(uint32_t addr, uint32_t bits)
{
    WR(addr, RD(addr) | bits);
}

static uint32_t pcr(const gnp_kl02_pin_t *p)
{
    return (p->port_b != 0u) ? PORTB_PCR(p->pin) : PORTA_PCR(p->pin);
}

static void cop_service(void)
{
    WR(SIM_SRVCOP, COP_KEY1);
    WR(SIM_SRVCOP, COP_KEY2);
}

/* 1 when the next tick came, 0 when the timer did not wrap in time. */
static int tick_came(void)
{
    uint32_t n;
    /* COUNTFLAG is set when the counter wraps and cleared by this read, so
     * ticks stay on a fixed 100 ms grid whatever the step took. */
    for (n = 0; n < TICK_POLL_LIMIT; n++) {
        if ((RD(SYST_CSR) & SYST_CSR_COUNTFLAG) != 0u) {
            return 1;
        }
    }
    return 0;
}

/* The wheels stopped whatever the peripherals' state: gates on (a TPM or
 * PORT access with its clock gated off is a bus error [RM]), both duties 0,
 * then the four bridge inputs taken from the timers and driven low. */
static void wheels_off(void)
{
    set_bits(SIM_SCGC5, SIM_SCGC5_PORTA | SIM_SCGC5_PORTB);
    set_bits(SIM_SCGC6, SIM_SCGC6_TPM0 | SIM_SCGC6_TPM1);
    WR(TPM_CV(TPM0_BASE, 0u), 0u);
    WR(TPM_CV(TPM0_BASE, 1u), 0u);
    WR(TPM_CV(TPM1_BASE, 0u), 0u);
    WR(TPM_CV(TPM1_BASE, 1u), 0u);
    WR(GPIOB_PCOR, PINS_BRIDGE);
    set_bits(GPIOB_PDDR, PINS_BRIDGE);
    WR(PORTB_PCR(PIN_RIGHT_FWD), PCR_MUX(MUX_GPIO));
    WR(PORTB_PCR(PIN_RIGHT_REV), PCR_MUX(MUX_GPIO));
    WR(PORTB_PCR(PIN_LEFT_FWD), PCR_MUX(MUX_GPIO));
    WR(PORTB_PCR(PIN_LEFT_REV), PCR_MUX(MUX_GPIO));
}

static void led(int on)
{
    WR(on ? GPIOB_PCOR : GPIOB_PSOR, 1u << PIN_LED);
}

/* One tick of the fault loop: paced by the tick timer if it still runs,
 * by the bounded poll if not; the watchdog is serviced either way, so the
 * robot stays stopped and blinking instead of resetting into the
 * controller again. */
static void fault_tick(void)
{
    (void)tick_came();
    cop_service();
}

static void stop(unsigned blinks) __attribute__((noreturn));
static void stop(unsigned blinks)
{
    wheels_off();
    /* Fed at once: the fault may have come after a full tick timeout. */
    cop_service();
    /* A fault before gnp_port_init() (a CPU exception) finds the tick timer
     * off: the blink code needs it. */
    WR(SYST_RVR, TICK_RELOAD);
    WR(SYST_CSR, SYST_CSR_ENABLE_CPU);
    WR(PORTB_PCR(PIN_LED), PCR_MUX(MUX_GPIO));
    led(0);
    set_bits(GPIOB_PDDR, 1u << PIN_LED);
    for (;;) {
        unsigned k;
        for (k = 0; k < (2u * blinks); k++) {
            led((k & 1u) == 0u);
            fault_tick();
            fault_tick();
        }
        for (k = 0; k < BLINK_PAUSE_TICKS; k++) {
            fault_tick();
        }
    }
}

uint32_t gnp_port_seed(void)
{
    return GNP_ROBOT_SEED;
}

void gnp_port_init(void)
{
    unsigned k;
    /* The COP runs from reset (1 s timeout) and COPC is write-once: set the
     * tick-sized timeout first, then restart its count. */
    WR(SIM_COPC, SIM_COPC_256MS);
    cop_service();

    set_bits(SIM_SCGC5, SIM_SCGC5_PORTA | SIM_SCGC5_PORTB);
    set_bits(SIM_SCGC6, SIM_SCGC6_TPM0 | SIM_SCGC6_TPM1 | SIM_SCGC6_ADC0);
    WR(SIM_SOPT2, (RD(SIM_SOPT2) & ~SIM_SOPT2_TPMSRC_MASK) | SIM_SOPT2_TPMSRC_FLL);

    WR(ADC0_CFG1, ADC_CFG1_10BIT);
    /* Analog function on every sensor pin: not all of them reset to it
     * (PTB5 resets to NMI_b). */
    for (k = 0; k < GNP_SENSORS; k++) {
        WR(pcr(&sensor_pin[k]), PCR_MUX(MUX_ANALOG));
    }

    /* Timers configured and running at duty 0 before the pins are handed
     * to them, so the bridges never see a glitch. */
    WR(TPM_MOD(TPM0_BASE), PWM_MOD);
    WR(TPM_MOD(TPM1_BASE), PWM_MOD);
    WR(TPM_CSC(TPM0_BASE, 0u), TPM_CSC_PWM);
    WR(TPM_CSC(TPM0_BASE, 1u), TPM_CSC_PWM);
    WR(TPM_CSC(TPM1_BASE, 0u), TPM_CSC_PWM);
    WR(TPM_CSC(TPM1_BASE, 1u), TPM_CSC_PWM);
    {
        gnp_wheels_t stop_wheels = {0, 0};
        gnp_port_set_wheels(stop_wheels);
    }
    WR(TPM_SC(TPM0_BASE), TPM_SC_CMOD_CLK);
    WR(TPM_SC(TPM1_BASE), TPM_SC_CMOD_CLK);
    WR(PORTB_PCR(PIN_RIGHT_FWD), PCR_MUX(MUX_TPM));
    WR(PORTB_PCR(PIN_RIGHT_REV), PCR_MUX(MUX_TPM));
    WR(PORTB_PCR(PIN_LEFT_FWD), PCR_MUX(MUX_TPM));
    WR(PORTB_PCR(PIN_LEFT_REV), PCR_MUX(MUX_TPM));

    WR(PORTB_PCR(PIN_LED), PCR_MUX(MUX_GPIO));
    led(0);
    set_bits(GPIOB_PDDR, 1u << PIN_LED);

    WR(SYST_RVR, TICK_RELOAD);
    WR(SYST_CVR, 0u);
    WR(SYST_CSR, SYST_CSR_ENABLE_CPU);
}

void gnp_port_wait_tick(void)
{
    if (!tick_came()) {
        stop(BLINKS_TICK_STALLED);
    }
    cop_service();
}

void gnp_port_read_sensors(uint16_t sensors[GNP_SENSORS])
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        uint32_t polls = 0;
        WR(ADC0_SC1A, sensor_pin[k].adc_channel); /* software trigger, no interrupt */
        while ((RD(ADC0_SC1A) & ADC_SC1_COCO) == 0u) {
            if (++polls == ADC_POLL_LIMIT) {
                stop(BLINKS_SENSOR_STALLED);
            }
        }
        sensors[k] = (uint16_t)(RD(ADC0_RA) & 0x3FFu);
    }
}

static void drive(uint32_t tpm, int speed)
{
    int s = gnp_sat_speed(speed);
    uint32_t duty = ((uint32_t)((s < 0) ? -s : s) * (PWM_MOD + 1u)) / (uint32_t)GNP_SPEED_MAX;
    /* One channel pulses, the other stays low: never both sides on. */
    WR(TPM_CV(tpm, 0u), s > 0 ? duty : 0u);
    WR(TPM_CV(tpm, 1u), s < 0 ? duty : 0u);
}

void gnp_port_set_wheels(gnp_wheels_t wheels)
{
    drive(TPM0_BASE, wheels.right);
    drive(TPM1_BASE, wheels.left);
}

void gnp_port_fault(const gnp_fault_t *fault)
{
    /* A CPU exception has no fault record; a rejected genome blinks its
     * status (1-14). */
    stop((fault == NULL) ? BLINKS_CPU_FAULT : (unsigned)fault->status);
}

/* Kinetis flash configuration field (0x400-0x40F, read at reset; layout
 * [RM] NV block): backdoor key and FPROT all ones (no key, no protection),
 * FSEC 0xFE (unsecured: the debugger keeps access; a wrong FSEC locks the
 * part), FOPT 0xFB = the erased 0xFF with NMI_DIS (bit 2) cleared: the NMI
 * pin function is off from reset, so sensor s1 on PTB5 reading 0 V cannot
 * raise an NMI before gnp_port_init() gives the pin to the ADC.  RESET_b
 * stays enabled (bit 3), the boot options stay at their defaults. */
__attribute__((section(".flash_config"), used)) const uint8_t gnp_kl02_flash_config[16] = {
    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0xFB, 0xFF, 0xFF};
