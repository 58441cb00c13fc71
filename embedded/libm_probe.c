/* The C library's double math on 4 000 arguments each, printed as bits, so that a
 * target's newlib and the host's glibc can be compared (docs/embedded.md: why the paper's
 * loop differs in the last bits between them):  "m <fn> <i> <bits>".  sin, cos on
 * [-4, 4] (the trajectory's and the models' angles), exp on [-40, 2], log on [1e-12, 10]
 * (the laws' |x|^p = exp(p log x)), pow(x, 0.3) on (0, 2]. */
#include <math.h>

#include "board.h"

static void put(const char *fn, int i, double v) {
    board_puts("m ");
    board_puts(fn);
    board_puts(" ");
    board_put_long(i);
    board_puts(" ");
    board_put_double_hex(v);
    board_puts("\n");
}

int main(void) {
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        const double u = (i + 0.5) / n;
        volatile double a = -4.0 + 8.0 * u, b = -40.0 + 42.0 * u, c = 1e-12 * pow(1e13, u),
                        d = 2.0 * u;
        put("sin", i, sin(a));
        put("cos", i, cos(a));
        put("exp", i, exp(b));
        put("log", i, log(c));
        put("pow", i, pow(d, 0.3));
    }
    board_puts("result ok\n");
    return 0;
}
