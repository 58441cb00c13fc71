/* The host build of the images' programs (board.h): stdout, exit(); no counter, heap seal
 * or stack painting (the host's no-allocation proof is csrc/tests/test_no_alloc.c). */
#include <stdio.h>
#include <stdlib.h>

#include "board.h"

void board_puts(const char *s) { fputs(s, stdout); }
void board_exit(int status) {
    fflush(stdout);
    exit(status);
}
uint32_t board_ticks(void) { return 0; }
double board_insns(uint32_t t0, uint32_t t1) { (void)t0; (void)t1; return 0.0; }
void board_counter_init(void) {}
double board_insns_per_tick(void) { return 0.0; }
void board_heap_seal(int on) { (void)on; }
size_t board_heap_used(void) { return 0; }
size_t board_heap_peak(void) { return 0; }
void board_stack_paint(void) {}
size_t board_stack_used(void) { return 0; }
