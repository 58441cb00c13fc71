// Calling CasADi-generated functions with memory sized at init from their work sizes.
#ifndef FOP_WORKSPACE_HPP
#define FOP_WORKSPACE_HPP

#include <initializer_list>

#include "fopgen.h"

namespace fop {

// One generated function: its evaluator and its work-size query.
struct GenFunction {
    int (*eval)(const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w,
                int mem);
    int (*work)(casadi_int *sz_arg, casadi_int *sz_res, casadi_int *sz_iw, casadi_int *sz_w);
    const char *name;
};

#define FOP_GEN_FUNCTION(fn) ::fop::GenFunction{fn, fn##_work, #fn}

// Scratch memory shared by a set of generated functions, sized to the largest of them.
// init() is the only call that allocates; call() never does.
class Workspace {
  public:
    Workspace() = default;
    Workspace(const Workspace &) = delete;
    Workspace &operator=(const Workspace &) = delete;
    ~Workspace() { release(); }

    // FOP_OK or FOP_ERR_NOMEM / FOP_ERR_GENERATED.
    int init(std::initializer_list<GenFunction> functions);
    void release();

    // Evaluate f(args...) -> (res...).  Returns FOP_OK or FOP_ERR_GENERATED (also when the
    // function's argument counts exceed what init() saw).
    int call(const GenFunction &f, std::initializer_list<const double *> args,
             std::initializer_list<double *> res);

  private:
    const casadi_real **arg_ = nullptr;
    casadi_real **res_ = nullptr;
    casadi_int *iw_ = nullptr;
    casadi_real *w_ = nullptr;
    casadi_int n_arg_ = 0, n_res_ = 0;
};

}  // namespace fop

#endif
