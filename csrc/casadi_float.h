/* Forced into the laws' generated function files of a single-precision build
 * (cmake/foptsmcEmbedded.cmake, FOPTSMC_REAL=float; with -Dcasadi_real=float and
 * -fsingle-precision-constant): CasADi's C calls the double functions of <math.h>, which
 * would promote every operand to double (software double on a Cortex-M4F); here they are
 * the float ones.  <math.h> is included first, so that its declarations are untouched
 * (the generated file's own #include <math.h> is then a no-op). */
#ifndef FOP_CASADI_FLOAT_H
#define FOP_CASADI_FLOAT_H
#include <math.h>
#define exp expf
#define log logf
#define sqrt sqrtf
#define fabs fabsf
#define sin sinf
#define cos cosf
#define pow powf
#define tan tanf
#define atan2 atan2f
#define floor floorf
#define fmin fminf
#define fmax fmaxf
#endif
