#include "workspace.hpp"

#include <cstdlib>

#include "foptsmc.h"
#include "status.hpp"

namespace fop {

int Workspace::init(std::initializer_list<GenFunction> functions) {
    release();
    casadi_int n_arg = 0, n_res = 0, n_iw = 0, n_w = 0;
    for (const GenFunction &f : functions) {
        casadi_int a = 0, r = 0, iw = 0, w = 0;
        if (f.work(&a, &r, &iw, &w) != 0)
            return fail(FOP_ERR_GENERATED, "%s_work() failed", f.name);
        if (a > n_arg) n_arg = a;
        if (r > n_res) n_res = r;
        if (iw > n_iw) n_iw = iw;
        if (w > n_w) n_w = w;
    }
    // +1: calloc(0) may return NULL; keep every pointer valid.
    arg_ = static_cast<const casadi_real **>(std::calloc(n_arg + 1, sizeof *arg_));
    res_ = static_cast<casadi_real **>(std::calloc(n_res + 1, sizeof *res_));
    iw_ = static_cast<casadi_int *>(std::calloc(n_iw + 1, sizeof *iw_));
    w_ = static_cast<casadi_real *>(std::calloc(n_w + 1, sizeof *w_));
    if (!arg_ || !res_ || !iw_ || !w_) {
        release();
        return fail(FOP_ERR_NOMEM, "cannot allocate the generated-code workspace");
    }
    n_arg_ = n_arg;
    n_res_ = n_res;
    return FOP_OK;
}

void Workspace::release() {
    std::free(arg_);
    std::free(res_);
    std::free(iw_);
    std::free(w_);
    arg_ = nullptr;
    res_ = nullptr;
    iw_ = nullptr;
    w_ = nullptr;
    n_arg_ = n_res_ = 0;
}

int Workspace::call(const GenFunction &f, std::initializer_list<const double *> args,
                    std::initializer_list<double *> res) {
    if (static_cast<casadi_int>(args.size()) > n_arg_ ||
        static_cast<casadi_int>(res.size()) > n_res_)
        return FOP_ERR_GENERATED;
    casadi_int i = 0;
    for (const double *a : args) arg_[i++] = a;
    i = 0;
    for (double *r : res) res_[i++] = r;
    return f.eval(arg_, res_, iw_, w_, 0) == 0 ? FOP_OK : FOP_ERR_GENERATED;
}

}  // namespace fop
