/* The emulated board's services for the images in embedded/ (startup.c; the host build of
 * the same programs: board_host.c): text output, exit status, an instruction counter
 * (SysTick under QEMU -icount shift=0, calibrated), the heap seal and stack painting. */
#ifndef FOP_EMBEDDED_BOARD_H
#define FOP_EMBEDDED_BOARD_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void board_puts(const char *s);         /* no newline added */
void board_put_u64_hex(uint64_t v);     /* 16 hex digits */
void board_put_double_hex(double v);    /* its bits, 16 hex digits */
void board_put_long(long long v);       /* decimal */
void board_put_fixed(double v, int decimals);  /* plain decimal, for reports only */
__attribute__((noreturn)) void board_exit(int status);

/* Instruction counter: board_ticks() counts down; board_insns(t0, t1) is the number of
 * instructions between two readings (SysTick ticks x the calibrated instructions per tick;
 * 0 on the host). */
uint32_t board_ticks(void);
double board_insns(uint32_t t0, uint32_t t1);
void board_counter_init(void);
double board_insns_per_tick(void);

/* Heap (heap.c): every malloc, calloc, realloc, free, posix_memalign after board_heap_seal(1)
 * prints "heap used after init" and exits with status 3.  board_heap_used() is the bytes
 * handed out since the start (the arena's high-water mark). */
void board_heap_seal(int on);
size_t board_heap_used(void); /* bytes live now (mallinfo) */
size_t board_heap_peak(void); /* the arena's high-water mark (sbrk) */

/* Stack painting: board_stack_paint() fills the free stack from 32 bytes below the caller's
 * frame with a pattern; board_stack_used() the bytes of it overwritten since (the deepest
 * use of what the caller called in between, within 32 bytes). */
void board_stack_paint(void);
size_t board_stack_used(void);

#ifdef __cplusplus
}
#endif
#endif
