// Robot descriptors: validation into an immutable fop_robot, the built-in PUMA 560 and
// URDF arms (UR5, Panda: generated/fopgen_arms.c), and model evaluation (M, h, G, C) through the generated code.
#include "robot.hpp"

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include "fopgen_abi.h"
#include "fopgen_params.h"
#include "portable.hpp"
#include "status.hpp"

static_assert(FOP_ROBOT_ABI_VERSION == FOPGEN_ROBOT_ABI_VERSION,
              "foptsmc.h's FOP_ROBOT_ABI_VERSION differs from the generated code's "
              "(symbolic/descriptor.py): regenerate generated/");

extern "C" {
// generated/fopgen_arms.c (csrc/builtin_arms_off.c: empty, -DFOPTSMC_BUILTIN_ARMS=OFF)
extern const fop_robot_desc *(*const fopgen_builtin_arms[])(void);
extern const int fopgen_n_builtin_arms;
}

namespace {

// Expected shape of one input or output.
enum Shape { kEnd = 0, kVec, kMat, kScalar, kPlantP };

struct Spec {
    const char *field;
    const fop_function fop_robot_desc::*fn;
    bool optional;
    Shape in[9];
    Shape out[4];
};

const Spec kSpecs[] = {
    {"mass", &fop_robot_desc::mass, false, {kVec}, {kMat}},
    {"bias", &fop_robot_desc::bias, false, {kVec, kVec}, {kVec}},
    {"gravity", &fop_robot_desc::gravity, false, {kVec}, {kVec}},
    {"coriolis", &fop_robot_desc::coriolis, true, {kVec, kVec}, {kMat}},
    {"plant", &fop_robot_desc::plant, false, {kScalar, kVec, kVec, kVec, kPlantP}, {kMat, kVec}},
    {"inverse_dynamics", &fop_robot_desc::inverse_dynamics, false, {kVec, kVec, kVec}, {kVec}},
};

void dims(Shape s, int n, long long *rows, long long *cols) {
    *cols = 1;
    switch (s) {
        case kVec: *rows = n; break;
        case kMat: *rows = n; *cols = n; break;
        case kScalar: *rows = 1; break;
        case kPlantP: *rows = FOPGEN_PLANT_NP; break;
        default: *rows = 0; break;
    }
}

int count(const Shape *list, int cap) {
    int k = 0;
    while (k < cap && list[k] != kEnd) ++k;
    return k;
}

// CasADi's compact form of a dense pattern is {nrow, ncol, 1}.
int check_pattern(const char *robot, const char *field, const char *what, long long i,
                  const long long *sp, Shape s, int n) {
    long long rows = 0, cols = 0;
    dims(s, n, &rows, &cols);
    if (!sp || sp[0] != rows || sp[1] != cols || sp[2] != 1)
        return fop::fail(FOP_ERR_ROBOT,
                         "robot %s: %s %s %lld must be dense %lld x %lld, the descriptor has %s",
                         robot, field, what, i, rows, cols,
                         !sp ? "no sparsity" : (sp[2] != 1 ? "a sparse pattern" : "other dims"));
    return FOP_OK;
}

int validate(const fop_robot_desc *d, fop_robot *r) {
    if (!d) return fop::fail(FOP_ERR_NULL, "fop_robot_create: desc is NULL");
    if (d->abi_version != FOP_ROBOT_ABI_VERSION)
        return fop::fail(FOP_ERR_ROBOT,
                         "robot descriptor ABI version %d, this library needs %d: regenerate "
                         "the robot with this foptsmc version", d->abi_version,
                         FOP_ROBOT_ABI_VERSION);
    const char *name = d->name ? d->name : "(unnamed)";
    if (!d->name) return fop::fail(FOP_ERR_ROBOT, "robot descriptor has no name");
    if (d->nq < 1 || d->nq > FOP_MAX_JOINTS)
        return fop::fail(FOP_ERR_ROBOT, "robot %s: nq = %d must lie in [1, %d]", name, d->nq,
                         FOP_MAX_JOINTS);
    const int n = d->nq;
    // The functions first: their sizes prove nq before any nq-long array is read.
    fop::WorkSizes sizes;
    for (const Spec &s : kSpecs) {
        const fop_function &f = d->*(s.fn);
        if (!f.eval) {
            if (s.optional) continue;
            return fop::fail(FOP_ERR_ROBOT, "robot %s: function %s is missing", name, s.field);
        }
        if (!f.work || !f.n_in || !f.n_out || !f.sparsity_in || !f.sparsity_out)
            return fop::fail(FOP_ERR_ROBOT, "robot %s: function %s lacks an entry point", name,
                             s.field);
        // The plant has two forms (plant.cpp): (M, force), or qdd, the forward dynamics.
        static const Shape kPlantQdd[4] = {kVec};
        const Shape *outs =
            s.fn == &fop_robot_desc::plant && f.n_out() == 1 ? kPlantQdd : s.out;
        const int n_in = count(s.in, 9), n_out = count(outs, 4);
        if (f.n_in() != n_in || f.n_out() != n_out)
            return fop::fail(FOP_ERR_ROBOT,
                             "robot %s: %s has %lld inputs and %lld outputs, expected %d and %d",
                             name, s.field, f.n_in(), f.n_out(), n_in, n_out);
        for (int i = 0; i < n_in; ++i) {
            int st = check_pattern(name, s.field, "input", i, f.sparsity_in(i), s.in[i], n);
            if (st != FOP_OK) return st;
        }
        for (int i = 0; i < n_out; ++i) {
            int st = check_pattern(name, s.field, "output", i, f.sparsity_out(i), outs[i], n);
            if (st != FOP_OK) return st;
        }
        int st = sizes.add(f);
        if (st != FOP_OK) return st;
    }
    if (!d->joint_names) return fop::fail(FOP_ERR_ROBOT, "robot %s: no joint names", name);
    for (int i = 0; i < n; ++i)
        if (!d->joint_names[i])
            return fop::fail(FOP_ERR_ROBOT, "robot %s: joint name %d is NULL", name, i);
    const struct {
        const double *v;
        const char *what;
        bool positive;
    } arrays[] = {{d->torque_limit, "torque_limit", true},
                  {d->velocity_limit, "velocity_limit", true},
                  {d->position_lower, "position_lower", false},
                  {d->position_upper, "position_upper", false},
                  {d->home, "home", false}};
    for (const auto &a : arrays) {
        if (!a.v) continue;
        for (int i = 0; i < n; ++i) {
            const bool bad = a.positive ? !(a.v[i] > 0) : std::isnan(a.v[i]);
            if (bad)
                return fop::fail(FOP_ERR_ROBOT, "robot %s: %s[%d] = %g is invalid", name, a.what,
                                 i, a.v[i]);
        }
    }
    for (int i = 0; d->home && i < n; ++i)
        if (!std::isfinite(d->home[i]))
            return fop::fail(FOP_ERR_ROBOT, "robot %s: home[%d] = %g is not finite", name, i,
                             d->home[i]);
    if (!d->content_hash || !d->casadi_version)
        return fop::fail(FOP_ERR_ROBOT, "robot %s: content_hash or casadi_version is NULL", name);
    r->desc = d;
    r->nq = n;
    r->sizes = sizes;
    return FOP_OK;
}

// One evaluation with scratch memory allocated for it (analysis calls, not steps).
// The result (`count` values) must be finite: FOP_ERR_NUMERIC otherwise.
int eval_once(const fop_robot *r, const fop_function &f, std::initializer_list<const double *> args,
              double *res, int count) {
    FOP_TRY {
        fop::Workspace ws;
        int s = ws.init(r->sizes);
        if (s != FOP_OK) return s;
        if (ws.call(f, args, {res}) != FOP_OK)
            return fop::fail(FOP_ERR_GENERATED, "generated %s failed", f.name);
    } FOP_CATCH_ALL {  // no C++ exception crosses the C API
        return fop::fail(FOP_ERR_NOMEM, "out of memory");
    }
    if (!fop::all_finite(res, count))
        return fop::fail(FOP_ERR_NUMERIC, "%s: the result is not finite (inputs too large?)",
                         f.name);
    return FOP_OK;
}

int check_inputs(const char *fn, const fop_robot *r, std::initializer_list<const double *> in,
                 const void *out) {
    if (!r) return fop::fail(FOP_ERR_NULL, "%s: robot is NULL", fn);
    for (const double *v : in) {
        if (!v) return fop::fail(FOP_ERR_NULL, "%s: an input is NULL", fn);
        if (!fop::all_finite(v, r->nq))
            return fop::fail(FOP_ERR_NONFINITE, "%s: an input contains NaN or Inf", fn);
    }
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: the output is NULL", fn);
    return FOP_OK;
}

}  // namespace

extern "C" {

int fop_robot_create(const fop_robot_desc *desc, fop_robot **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_robot_create: out is NULL");
    *out = nullptr;
    fop_robot tmp;
    int s = validate(desc, &tmp);
    if (s != FOP_OK) return s;
    void *mem = std::calloc(1, sizeof(fop_robot));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the robot");
    fop_robot *r = new (mem) fop_robot(tmp);
    r->owned = true;
    *out = r;
    return FOP_OK;
}

void fop_robot_destroy(fop_robot *r) {
    if (!r || !r->owned) return;  // the built-in robot is never freed
    r->~fop_robot();
    std::free(r);
}

const fop_robot *fop_robot_puma560(void) {
    // Initialised once, thread-safely; validated like any descriptor (tested).
    static const fop_robot builtin = [] {
        fop_robot r;
        if (validate(fop_robot_desc_puma560(), &r) != FOP_OK) std::abort();
        return r;
    }();
    return &builtin;
}

const fop_robot *fop_robot_ur5(void) { return fop_robot_builtin("ur5"); }

const fop_robot *fop_robot_panda(void) { return fop_robot_builtin("panda"); }

const fop_robot *fop_robot_builtin(const char *name) {
    fop::clear_last_error();
    if (!name) {
        fop::fail(FOP_ERR_NULL, "fop_robot_builtin: name is NULL");
        return nullptr;
    }
    if (std::strcmp(name, "puma560") == 0) return fop_robot_puma560();
    // The arms of the table, validated once, thread-safely (like the PUMA 560).
    enum { kMaxArms = 8 };
    struct Arms {
        fop_robot robot[kMaxArms];
        int n;
    };
    static const Arms arms = [] {
        Arms a{};
        a.n = fopgen_n_builtin_arms;
        if (a.n < 0 || a.n > kMaxArms) std::abort();  // generated/fopgen_arms.c: 2 arms
        for (int i = 0; i < a.n; ++i)
            if (validate(fopgen_builtin_arms[i](), &a.robot[i]) != FOP_OK) std::abort();
        return a;
    }();
    for (int i = 0; i < arms.n; ++i)
        if (std::strcmp(arms.robot[i].desc->name, name) == 0) return &arms.robot[i];
    if (std::strcmp(name, "ur5") == 0 || std::strcmp(name, "panda") == 0)
        fop::fail(FOP_ERR_CONFIG, "robot %s is not built into this library (configured with "
                  "-DFOPTSMC_BUILTIN_ARMS=OFF): generate it with `foptsmc codegen --robot %s`",
                  name, name);
    else
        fop::fail(FOP_ERR_CONFIG, "no built-in robot %.64s: the built-in robots are puma560, "
                  "ur5, panda", name);
    return nullptr;
}

int fop_robot_nq(const fop_robot *r) { return r ? r->nq : 0; }
const char *fop_robot_name(const fop_robot *r) { return r ? r->desc->name : ""; }
const fop_robot_desc *fop_robot_desc_of(const fop_robot *r) { return r ? r->desc : nullptr; }

int fop_robot_mass(const fop_robot *r, const double *q, double *m) {
    fop::clear_last_error();
    int s = check_inputs("fop_robot_mass", r, {q}, m);
    return s != FOP_OK ? s : eval_once(r, r->desc->mass, {q}, m, r->nq * r->nq);
}

int fop_robot_bias(const fop_robot *r, const double *q, const double *qd, double *h) {
    fop::clear_last_error();
    int s = check_inputs("fop_robot_bias", r, {q, qd}, h);
    return s != FOP_OK ? s : eval_once(r, r->desc->bias, {q, qd}, h, r->nq);
}

int fop_robot_gravity(const fop_robot *r, const double *q, double *g) {
    fop::clear_last_error();
    int s = check_inputs("fop_robot_gravity", r, {q}, g);
    return s != FOP_OK ? s : eval_once(r, r->desc->gravity, {q}, g, r->nq);
}

int fop_robot_coriolis(const fop_robot *r, const double *q, const double *qd, double *c) {
    fop::clear_last_error();
    int s = check_inputs("fop_robot_coriolis", r, {q, qd}, c);
    if (s != FOP_OK) return s;
    if (!r->desc->coriolis.eval)
        return fop::fail(FOP_ERR_CONFIG, "robot %s has no generated C(q, qd) (only h = C qd + G)",
                         r->desc->name);
    return eval_once(r, r->desc->coriolis, {q, qd}, c, r->nq * r->nq);
}

}  // extern "C"
