/* Number output of the images and of their host builds (board.h), over board_puts only: no
 * stdio, so the image links no printf. */
#include <string.h>

#include "board.h"

void board_put_u64_hex(uint64_t v) {
    char buf[17];
    for (int i = 15; i >= 0; --i) {
        buf[i] = "0123456789abcdef"[v & 0xF];
        v >>= 4;
    }
    buf[16] = '\0';
    board_puts(buf);
}

void board_put_double_hex(double v) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    board_put_u64_hex(bits);
}

void board_put_long(long long v) {
    char buf[24];
    int i = 23;
    buf[i] = '\0';
    const int neg = v < 0;
    unsigned long long u = neg ? 0ULL - (unsigned long long)v : (unsigned long long)v;
    do {
        buf[--i] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (neg) buf[--i] = '-';
    board_puts(buf + i);
}

void board_put_fixed(double v, int decimals) {
    if (v < 0) {
        board_puts("-");
        v = -v;
    }
    double scale = 1.0;
    for (int i = 0; i < decimals; ++i) scale *= 10.0;
    const unsigned long long all = (unsigned long long)(v * scale + 0.5);
    const unsigned long long whole = all / (unsigned long long)scale;
    unsigned long long frac = all % (unsigned long long)scale;
    board_put_long((long long)whole);
    if (decimals > 0) {
        char buf[24];
        buf[decimals] = '\0';
        for (int i = decimals - 1; i >= 0; --i) {
            buf[i] = (char)('0' + frac % 10);
            frac /= 10;
        }
        board_puts(".");
        board_puts(buf);
    }
}
