/* The images' heap, and the trap that proves the runtime needs no heap after create:
 * newlib's own malloc (nano) over a static arena (_sbrk below: the heap's RAM is part of
 * .bss, bounded and counted), every entry point wrapped at link time (-Wl,--wrap=malloc
 * ..., images.cmake): once board_heap_seal(1) is called, any malloc, calloc, realloc,
 * memalign or free -- from the runtime, libstdc++ or newlib -- prints "heap used after
 * init" and exits with status 3. */
#include <errno.h>
#include <malloc.h>
#include <stddef.h>
#include <stdint.h>

#include "board.h"

#ifndef FOP_HEAP_SIZE
#define FOP_HEAP_SIZE (96 * 1024)
#endif

static unsigned char arena[FOP_HEAP_SIZE] __attribute__((aligned(8)));
static size_t brk_top;
static int sealed;

void board_heap_seal(int on) { sealed = on; }
size_t board_heap_peak(void) { return brk_top; }
size_t board_heap_used(void) {
    struct mallinfo mi = mallinfo();
    return (size_t)mi.uordblks;
}

void *_sbrk(ptrdiff_t incr) {
    if (incr < 0 ? (size_t)-incr > brk_top : (size_t)incr > FOP_HEAP_SIZE - brk_top) {
        errno = ENOMEM;
        return (void *)-1;
    }
    void *old = arena + brk_top;
    brk_top += (size_t)incr;
    return old;
}

static void check_sealed(const char *what) {
    if (!sealed) return;
    sealed = 0;
    board_puts("heap used after init: ");
    board_puts(what);
    board_puts("\n");
    board_exit(3);
}

struct _reent;
void *__real_malloc(size_t);
void __real_free(void *);
void *__real_calloc(size_t, size_t);
void *__real_realloc(void *, size_t);
void *__real_memalign(size_t, size_t);
void *__real__malloc_r(struct _reent *, size_t);
void __real__free_r(struct _reent *, void *);
void *__real__calloc_r(struct _reent *, size_t, size_t);
void *__real__realloc_r(struct _reent *, void *, size_t);
void *__real__memalign_r(struct _reent *, size_t, size_t);

void *__wrap_malloc(size_t n) { check_sealed("malloc"); return __real_malloc(n); }
void __wrap_free(void *p) { if (p) check_sealed("free"); __real_free(p); }
void *__wrap_calloc(size_t k, size_t n) { check_sealed("calloc"); return __real_calloc(k, n); }
void *__wrap_realloc(void *p, size_t n) { check_sealed("realloc"); return __real_realloc(p, n); }
void *__wrap_memalign(size_t a, size_t n) { check_sealed("memalign"); return __real_memalign(a, n); }
void *__wrap__malloc_r(struct _reent *r, size_t n) { check_sealed("malloc"); return __real__malloc_r(r, n); }
void __wrap__free_r(struct _reent *r, void *p) { if (p) check_sealed("free"); __real__free_r(r, p); }
void *__wrap__calloc_r(struct _reent *r, size_t k, size_t n) { check_sealed("calloc"); return __real__calloc_r(r, k, n); }
void *__wrap__realloc_r(struct _reent *r, void *p, size_t n) { check_sealed("realloc"); return __real__realloc_r(r, p, n); }
void *__wrap__memalign_r(struct _reent *r, size_t a, size_t n) { check_sealed("memalign"); return __real__memalign_r(r, a, n); }
