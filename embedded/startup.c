/* Start-up code of the emulated Cortex-M images (QEMU mps2-an500 / mps2-an386): the vector
 * table, the reset handler (FPU on, .data copied, .bss zeroed, constructors, main, exit),
 * semihosting output and exit, the SysTick instruction counter and stack painting.  No
 * newlib stdio: the output is the semihosting SYS_WRITE0 call. */
#include <stdint.h>
#include <string.h>

#include "board.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];
extern void __libc_init_array(void);
int main(void);

void fop_reset_handler(void);
static void fault_handler(void);
static void spin_handler(void) { for (;;) {} }

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))__stack_top, fop_reset_handler, spin_handler, fault_handler,
    fault_handler, fault_handler, fault_handler, 0, 0, 0, 0, spin_handler, spin_handler, 0,
    spin_handler, spin_handler};

/* -O2 would turn the loops below into memcpy/memset calls; they run before anything else. */
__attribute__((optimize("no-tree-loop-distribute-patterns"), noreturn))
void fop_reset_handler(void) {
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;  /* CP10, CP11: full access to the FPU */
    __asm volatile("dsb\n\tisb" ::: "memory");
    for (uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
    for (uint32_t *d = __bss_start; d < __bss_end;) *d++ = 0;
    __libc_init_array();
    board_exit(main());
    for (;;) {}
}

/* newlib's __libc_init_array calls _init (crti's, absent with -nostartfiles). */
void _init(void) {}
void _fini(void) {}
void *__dso_handle = 0;

/* ---- semihosting (ARM DUI 0471: bkpt 0xAB, r0 = operation, r1 = argument) */
static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void board_puts(const char *s) { semihost(0x04, s); /* SYS_WRITE0 */ }

__attribute__((noreturn)) void board_exit(int status) {
    /* SYS_EXIT_EXTENDED: ADP_Stopped_ApplicationExit with the status as subcode. */
    const uint32_t block[2] = {0x20026u, (uint32_t)status};
    semihost(0x20, block);
    for (;;) {}
}

/* newlib's abort() and exit() end here (the runtime calls abort() on a broken built-in
 * table only). */
__attribute__((noreturn)) void _exit(int status) {
    board_puts("_exit called\n");
    board_exit(status ? status : 0);
}

static void fault_handler(void) {
    board_puts("HARD FAULT\n");
    board_exit(4);
}

/* ---- instruction counter: SysTick on the processor clock, counting down from 2^24 - 1.
 * Under -icount shift=0 QEMU advances virtual time by 1 ns per instruction and the SysTick
 * by its clock: instructions per tick are calibrated on a loop of known length. */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
static double insns_per_tick = 0.0;

uint32_t board_ticks(void) { return SYST_CVR; }

static double ticks_between(uint32_t t0, uint32_t t1) {
    return (double)((t0 - t1) & 0xFFFFFFu);
}

double board_insns(uint32_t t0, uint32_t t1) { return ticks_between(t0, t1) * insns_per_tick; }
double board_insns_per_tick(void) { return insns_per_tick; }

void board_counter_init(void) {
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 0x5u; /* enable, processor clock, no interrupt */
    /* 2 x 1 000 000 instructions (subs, bne) between two readings. */
    uint32_t n = 1000000u;
    const uint32_t t0 = board_ticks();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    const uint32_t t1 = board_ticks();
    insns_per_tick = 2000000.0 / ticks_between(t0, t1);
}

/* ---- stack painting */
#define PAINT 0xC5A5C5A5u
static uint32_t *painted_from;

__attribute__((noinline)) void board_stack_paint(void) {
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    painted_from = sp - 8; /* 32 bytes below this function's frame: the loop needs no stack */
    for (uint32_t *p = __stack_limit; p < painted_from; ++p) *p = PAINT;
}

size_t board_stack_used(void) {
    uint32_t *p = __stack_limit;
    while (p < painted_from && *p == PAINT) ++p;
    return (size_t)(painted_from - p) * 4u;
}
