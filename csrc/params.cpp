// FoPtSMC parameters: Table 1 defaults, the phi bound, and range validation (Section 5).
#include <cmath>

#include "foptsmc.h"
#include "status.hpp"

extern "C" {

void fop_foptsmc_params_default(fop_foptsmc_params *p) {
    if (!p) return;
    // Table 1.
    p->a1 = 6.0;
    p->a2 = 6.0;
    p->a3 = 0.0002;
    p->b1 = 30.0;
    p->b2 = 30.0;
    p->eta = 0.3;
    p->mu = 0.1;
    p->alpha = 0.01;
    // Bound on |M^-1 (v_u + v_d)|, not in the paper; derivation in README ("phi bound").
    p->phi1 = 3.7;
    p->phi2 = 0.0;
    p->phi3 = 0.61;
    // The paper's rule for |e|^(-eta/2) at e = 0.
    p->e_min = 0.0;
}

int fop_foptsmc_params_check(const fop_foptsmc_params *p) {
    fop::clear_last_error();
    if (!p) return fop::fail(FOP_ERR_NULL, "parameters pointer is NULL");
    struct Field {
        const char *name;
        double value;
        double lo, hi;  // open interval (lo, hi) or half-open [lo, hi) if closed_lo
        bool closed_lo;
    };
    const Field fields[] = {
        {"a1", p->a1, 0.0, INFINITY, false},   {"a2", p->a2, 0.0, INFINITY, false},
        {"a3", p->a3, 0.0, INFINITY, false},   {"b1", p->b1, 0.0, INFINITY, false},
        {"b2", p->b2, 0.0, INFINITY, false},   {"eta", p->eta, 0.0, 1.0, false},
        {"mu", p->mu, 0.0, 1.0, false},        {"alpha", p->alpha, 0.0, 1.0, false},
        {"phi1", p->phi1, 0.0, INFINITY, true}, {"phi2", p->phi2, 0.0, INFINITY, true},
        {"phi3", p->phi3, 0.0, INFINITY, true}, {"e_min", p->e_min, 0.0, INFINITY, true},
    };
    for (const Field &f : fields) {
        if (!std::isfinite(f.value))
            return fop::fail(FOP_ERR_NONFINITE, "parameter %s = %g is not finite", f.name,
                             f.value);
        const bool above = f.closed_lo ? f.value >= f.lo : f.value > f.lo;
        if (!above || !(f.value < f.hi)) {
            if (f.hi == INFINITY)
                return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must be %s 0", f.name,
                                 f.value, f.closed_lo ? ">=" : ">");
            return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must lie in (0, 1)", f.name,
                             f.value);
        }
    }
    return FOP_OK;
}

}  // extern "C"
