// Calling generated functions (fop_function of a robot descriptor) with memory sized at init
// from their work sizes.
#ifndef FOP_WORKSPACE_HPP
#define FOP_WORKSPACE_HPP

#include <initializer_list>

#include "foptsmc.h"

namespace fop {

// Work sizes of a set of generated functions (the largest of each).
struct WorkSizes {
    long long arg = 0, res = 0, iw = 0, w = 0;
    // FOP_OK, or FOP_ERR_ROBOT if f's _work() fails (message via fail()).
    int add(const fop_function &f);
};

// Scratch memory shared by a set of generated functions.  init() is the only call that
// allocates; call() never does.
class Workspace {
  public:
    Workspace() = default;
    Workspace(const Workspace &) = delete;
    Workspace &operator=(const Workspace &) = delete;
    ~Workspace() { release(); }

    // FOP_OK or FOP_ERR_NOMEM.
    int init(const WorkSizes &sizes);
    void release();

    // The step's form: ws.in(a0, a1, ...).out(r0, ...).eval(f) evaluates f(a...) -> (r...).
    // Each pointer is stored straight into the argument tables.  (Going through an
    // initializer_list builds a temporary array on the stack with 8-byte stores, which the
    // compiler then copies with 16-byte loads: a failed store-to-load forward, measured at
    // 10-15 cycles per generated call.)  eval() returns FOP_OK or FOP_ERR_GENERATED (also
    // when in() or out() got more pointers than init() saw).
    template <typename... A>
    Workspace &in(A... args) {
        bad_ = static_cast<long long>(sizeof...(A)) > n_arg_;
        if (!bad_) {
            long long i = 0;
            ((arg_[i++] = static_cast<const double *>(args)), ...);
        }
        return *this;
    }
    template <typename... R>
    Workspace &out(R... res) {
        if (static_cast<long long>(sizeof...(R)) > n_res_) {
            bad_ = true;
        } else {
            long long i = 0;
            ((res_[i++] = static_cast<double *>(res)), ...);
        }
        return *this;
    }
    int eval(const fop_function &f) {
        if (bad_) return FOP_ERR_GENERATED;
        return f.eval(arg_, res_, iw_, w_, 0) == 0 ? FOP_OK : FOP_ERR_GENERATED;
    }

    // Evaluate f(args...) -> (res...) from lists (analysis calls; steps use in/out/eval).
    // Returns FOP_OK or FOP_ERR_GENERATED (also when the argument counts exceed what init()
    // saw).
    int call(const fop_function &f, std::initializer_list<const double *> args,
             std::initializer_list<double *> res) {
        if (static_cast<long long>(args.size()) > n_arg_ ||
            static_cast<long long>(res.size()) > n_res_)
            return FOP_ERR_GENERATED;
        long long i = 0;
        for (const double *a : args) arg_[i++] = a;
        i = 0;
        for (double *r : res) res_[i++] = r;
        return f.eval(arg_, res_, iw_, w_, 0) == 0 ? FOP_OK : FOP_ERR_GENERATED;
    }

    // Scratch of the generated calls, for callers that keep argument tables of their own
    // (the controller's per-stage tables, filled once at create).
    long long *iw() { return iw_; }
    double *w() { return w_; }

  private:
    const double **arg_ = nullptr;
    double **res_ = nullptr;
    long long *iw_ = nullptr;
    double *w_ = nullptr;
    long long n_arg_ = 0, n_res_ = 0;
    bool bad_ = false;
};

}  // namespace fop

#endif
