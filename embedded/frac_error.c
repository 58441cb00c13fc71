/* The fractional engine alone (fop_frac_*, default SOE configuration, dt = 1e-4 s) on a
 * fixed signal, so that a single-precision build's D^alpha and D^(1+alpha) can be compared
 * with the double build's (embedded/compare_frac.py; docs/embedded.md).  Orders 0.01 (the
 * paper's) and 0.5; x_n = 0.5 + sin(2 pi 3 t_n) + (t_n >= 0.5), 20 000 samples (2 s);
 * every 50th sample is printed as "f <alpha x 100> <n> <D^a bits> <D^(1+a) bits>". */
#include <math.h>

#include "board.h"
#include "foptsmc.h"

int main(void) {
    const double dt = 1e-4, orders[2] = {0.01, 0.5};
    for (int o = 0; o < 2; ++o) {
        fop_frac *f = 0;
        if (fop_frac_create(orders[o], dt, 1, 0, &f) != FOP_OK) {
            board_puts("create failed\n");
            return 1;
        }
        for (long long n = 0; n < 20000; ++n) {
            const double t = n * dt;
            const double x = 0.5 + sin(2.0 * 3.14159265358979323846 * 3.0 * t) + (t >= 0.5 ? 1.0 : 0.0);
            double ya = 0, yb = 0;
            if (fop_frac_step(f, &x, &ya, &yb) != FOP_OK) {
                board_puts("step failed\n");
                return 1;
            }
            if (n % 50 == 0) {
                board_puts("f ");
                board_put_long((long long)(orders[o] * 100 + 0.5));
                board_puts(" ");
                board_put_long(n);
                board_puts(" ");
                board_put_double_hex(ya);
                board_puts(" ");
                board_put_double_hex(yb);
                board_puts("\n");
            }
        }
        fop_frac_destroy(f);
    }
    board_puts("result ok\n");
    return 0;
}
