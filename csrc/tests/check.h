/* Minimal assertion helpers for the C tests: each failed check prints and is counted. */
#ifndef FOP_CHECK_H
#define FOP_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures = 0;

#define CHECK(cond)                                                               \
    do {                                                                          \
        if (!(cond)) {                                                            \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
            ++check_failures;                                                     \
        }                                                                         \
    } while (0)

#define CHECK_CLOSE(a, b, tol)                                                    \
    do {                                                                          \
        double a_ = (a), b_ = (b), t_ = (tol);                                    \
        if (!(fabs(a_ - b_) <= t_)) {                                             \
            fprintf(stderr, "%s:%d: CHECK_CLOSE failed: %s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", \
                    __FILE__, __LINE__, #a, a_, #b, b_, fabs(a_ - b_), t_);       \
            ++check_failures;                                                     \
        }                                                                         \
    } while (0)

#define CHECK_STATUS(call, expected)                                              \
    do {                                                                          \
        int s_ = (call);                                                          \
        if (s_ != (expected)) {                                                   \
            fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d; last error: %s\n", \
                    __FILE__, __LINE__, #call, s_, fop_status_string(s_), (expected), \
                    fop_last_error());                                            \
            ++check_failures;                                                     \
        }                                                                         \
    } while (0)

/* fop_last_error() mentions `word`. */
#define CHECK_MSG(word)                                                              \
    do {                                                                             \
        if (strstr(fop_last_error(), (word)) == NULL) {                              \
            fprintf(stderr, "%s:%d: last error \"%s\" does not mention \"%s\"\n",    \
                    __FILE__, __LINE__, fop_last_error(), (word));                   \
            ++check_failures;                                                        \
        }                                                                            \
    } while (0)

#define CHECK_REPORT(name)                                                        \
    (printf("%s: %s (%d failed checks)\n", name, check_failures ? "FAIL" : "ok",  \
            check_failures),                                                      \
     check_failures ? 1 : 0)

#endif
