// Law descriptors (fop_law_desc): validation, the parameter table (range and cross-row
// checks, introspection) and the built-in laws of the PUMA 560 (generated/fopgen_laws.c)
// and of the built-in URDF arms (generated/fopgen_arms.c).
#include <cmath>
#include <cstdio>
#include <cstring>

#include "controller.hpp"
#include "fopgen_abi.h"
#include "status.hpp"

static_assert(FOP_LAW_ABI_VERSION == FOPGEN_LAW_ABI_VERSION,
              "foptsmc.h's FOP_LAW_ABI_VERSION differs from the generated code's "
              "(symbolic/law_descriptor.py): regenerate generated/");

extern "C" {
// generated/fopgen_laws.c: the PUMA 560's built-in laws
extern const fop_law_desc *(*const fopgen_builtin_laws[])(void);
extern const int fopgen_n_builtin_laws;
// generated/fopgen_arms.c: every built-in law for each built-in URDF arm (UR5, Panda)
extern const fop_law_desc *(*const fopgen_arm_laws[])(void);
extern const int fopgen_n_arm_laws;
}

namespace {

// Expected shape of one input or output: rows for n joints.
enum Shape { kEnd = 0, kVec, kScalar, kChannels, kState, kParams, kAux };

struct Spec {
    const char *role;
    const fop_function fop_law_desc::*fn;
    Shape in[13];
    Shape out[4];
};

const Spec kSpecs[] = {
    {"signal", &fop_law_desc::signal, {kVec, kVec, kVec, kVec, kVec, kState, kParams},
     {kChannels}},
    {"surface", &fop_law_desc::surface,
     {kVec, kVec, kVec, kVec, kVec, kChannels, kChannels, kState, kParams, kScalar},
     {kVec, kAux}},
    {"torque", &fop_law_desc::torque,
     {kVec, kVec, kVec, kVec, kVec, kChannels, kChannels, kState, kParams, kScalar, kVec, kAux},
     {kVec, kVec, kState}},
    {"torque_plain", &fop_law_desc::torque_plain,
     {kVec, kVec, kVec, kVec, kVec, kChannels, kChannels, kState, kParams, kScalar, kVec, kAux},
     {kVec, kVec, kState}},
};

long long rows_of(Shape s, const fop_law_desc *d) {
    switch (s) {
        case kVec: return d->nq;
        case kScalar: return 1;
        case kChannels: return d->channels;
        case kState: return d->n_state;
        case kParams: return d->n_values;
        case kAux: return d->n_aux;
        default: return 0;
    }
}

int count(const Shape *list, int cap) {
    int k = 0;
    while (k < cap && list[k] != kEnd) ++k;
    return k;
}

int check_function(const fop_law_desc *d, const Spec &s) {
    const fop_function &f = d->*(s.fn);
    const char *name = d->name;
    if (!f.work || !f.n_in || !f.n_out || !f.sparsity_in || !f.sparsity_out)
        return fop::fail(FOP_ERR_ROBOT, "law %s: function %s lacks an entry point", name, s.role);
    const int n_in = count(s.in, 13), n_out = count(s.out, 4);
    if (f.n_in() != n_in || f.n_out() != n_out)
        return fop::fail(FOP_ERR_ROBOT,
                         "law %s: %s has %lld inputs and %lld outputs, expected %d and %d", name,
                         s.role, f.n_in(), f.n_out(), n_in, n_out);
    for (int io = 0; io < 2; ++io) {
        const int k = io == 0 ? n_in : n_out;
        for (int i = 0; i < k; ++i) {
            const long long *sp = io == 0 ? f.sparsity_in(i) : f.sparsity_out(i);
            const long long rows = rows_of(io == 0 ? s.in[i] : s.out[i], d);
            if (!sp || sp[0] != rows || sp[1] != 1 || sp[2] != 1)
                return fop::fail(FOP_ERR_ROBOT,
                                 "law %s: %s %s %d must be dense %lld x 1, the descriptor has %s",
                                 name, s.role, io == 0 ? "input" : "output", i, rows,
                                 !sp ? "no sparsity" : (sp[2] != 1 ? "a sparse pattern" : "other dims"));
        }
    }
    return FOP_OK;
}

// "name" or "name[i]" for a per-joint row's value i.
void value_name(char *buf, size_t cap, const fop_law_param &r, int i) {
    if (r.size == 1)
        std::snprintf(buf, cap, "%s", r.name);
    else
        std::snprintf(buf, cap, "%s[%d]", r.name, i);
}

int check_row(const fop_law_param &r, const double *v) {
    char nm[64];
    for (int i = 0; i < r.size; ++i) {
        const double x = v[r.offset + i];
        value_name(nm, sizeof nm, r, i);
        if (!std::isfinite(x))
            return fop::fail(FOP_ERR_NONFINITE, "parameter %s = %g is not finite", nm, x);
        const bool lo_closed = r.flags & FOP_PARAM_LO_CLOSED, hi_closed = r.flags & FOP_PARAM_HI_CLOSED;
        const bool above = lo_closed ? x >= r.lower : x > r.lower;
        const bool below = hi_closed ? x <= r.upper : x < r.upper;
        if (above && below) continue;
        if (r.upper == HUGE_VAL)
            return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must be %s %g", nm, x,
                             lo_closed ? ">=" : ">", r.lower);
        if (r.lower == -HUGE_VAL)
            return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must be %s %g", nm, x,
                             hi_closed ? "<=" : "<", r.upper);
        return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must lie in %c%g, %g%c", nm, x,
                         lo_closed ? '[' : '(', r.lower, r.upper, hi_closed ? ']' : ')');
    }
    return FOP_OK;
}

}  // namespace

namespace fop {

int law_params_check(const fop_law_desc *d, const double *p, int n) {
    if (!p) return fail(FOP_ERR_NULL, "law %s: the parameter vector is NULL", d->name);
    if (n != d->n_values)
        return fail(FOP_ERR_SIZE, "law %s: %d parameter values given, its table has %d", d->name,
                    n, d->n_values);
    // The rows' own ranges first, then the cross-row constraints (so that an invalid row is
    // named as such, not as a violated constraint).
    for (int j = 0; j < d->n_rows; ++j) {
        int s = check_row(d->rows[j], p);
        if (s != FOP_OK) return s;
    }
    for (int j = 0; j < d->n_rows; ++j) {
        const fop_law_param &r = d->rows[j];
        if (r.greater_than < 0) continue;
        const fop_law_param &o = d->rows[r.greater_than];
        char nm[64], on[64];
        for (int i = 0; i < r.size; ++i) {
            const int oi = o.size == 1 ? 0 : i;
            const double x = p[r.offset + i], y = p[o.offset + oi];
            if (!(x > y)) {
                value_name(nm, sizeof nm, r, i);
                value_name(on, sizeof on, o, oi);
                return fail(FOP_ERR_PARAM, "parameter %s = %g must be > %s = %g", nm, x, on, y);
            }
        }
    }
    return FOP_OK;
}

int law_check(const fop_law_desc *d) {
    if (!d) return fail(FOP_ERR_NULL, "law descriptor is NULL");
    if (d->abi_version != FOP_LAW_ABI_VERSION)
        return fail(FOP_ERR_ROBOT,
                    "law descriptor ABI version %d, this library needs %d: regenerate the law "
                    "with this foptsmc version", d->abi_version, FOP_LAW_ABI_VERSION);
    if (!d->name) return fail(FOP_ERR_ROBOT, "law descriptor has no name");
    const char *name = d->name;
    if (d->nq < 1 || d->nq > FOP_MAX_JOINTS)
        return fail(FOP_ERR_ROBOT, "law %s: nq = %d must lie in [1, %d]", name, d->nq,
                    FOP_MAX_JOINTS);
    if (!d->title || !d->robot_hash || !d->content_hash || !d->casadi_version || !d->state_doc)
        return fail(FOP_ERR_ROBOT, "law %s: a text field (title, hashes, state_doc) is NULL", name);
    if (d->n_rows < 0 || (d->n_rows > 0 && !d->rows) || d->n_values < 0 ||
        d->n_values > FOP_MAX_LAW_VALUES)
        return fail(FOP_ERR_ROBOT, "law %s: invalid table (%d rows, %d values; at most %d)", name,
                    d->n_rows, d->n_values, FOP_MAX_LAW_VALUES);
    int offset = 0;
    for (int j = 0; j < d->n_rows; ++j) {
        const fop_law_param &r = d->rows[j];
        if (!r.name || !r.unit || !r.doc)
            return fail(FOP_ERR_ROBOT, "law %s: row %d has a NULL name, unit or doc", name, j);
        const bool per_joint = r.flags & FOP_PARAM_PER_JOINT;
        if (r.size != (per_joint ? d->nq : 1) || r.offset != offset)
            return fail(FOP_ERR_ROBOT, "law %s: row %s has size %d at offset %d, expected %d at %d",
                        name, r.name, r.size, r.offset, per_joint ? d->nq : 1, offset);
        if (std::isnan(r.lower) || std::isnan(r.upper) || !(r.lower <= r.upper) ||
            !std::isfinite(r.default_value))
            return fail(FOP_ERR_ROBOT, "law %s: row %s has invalid bounds or default", name, r.name);
        if (r.greater_than < -1 || r.greater_than >= d->n_rows || r.greater_than == j)
            return fail(FOP_ERR_ROBOT, "law %s: row %s: greater_than = %d is not another row", name,
                        r.name, r.greater_than);
        offset += r.size;
    }
    if (offset != d->n_values)
        return fail(FOP_ERR_ROBOT, "law %s: the rows hold %d values, n_values is %d", name, offset,
                    d->n_values);
    if (d->channels < 0 || d->channels > fop::kFracMaxChannels)
        return fail(FOP_ERR_ROBOT, "law %s: channels = %d must lie in [0, %d]", name, d->channels,
                    fop::kFracMaxChannels);
    if (d->channels > 0) {
        if (d->order_row < 0 || d->order_row >= d->n_rows ||
            d->rows[d->order_row].size != 1 || !(d->rows[d->order_row].flags & FOP_PARAM_ORDER))
            return fail(FOP_ERR_ROBOT, "law %s: order_row = %d is not a scalar ORDER row", name,
                        d->order_row);
        if (!d->signal.eval)
            return fail(FOP_ERR_ROBOT, "law %s: a law with channels needs a signal function", name);
    } else if (d->order_row != -1 || d->signal.eval) {
        return fail(FOP_ERR_ROBOT, "law %s: no channels, but an order row or a signal", name);
    }
    if (d->n_state < 0 || d->n_state > 8 * d->nq || d->n_aux < 0 || d->n_aux > 8 * d->nq ||
        !std::isfinite(d->state_init))
        return fail(FOP_ERR_ROBOT, "law %s: n_state = %d, n_aux = %d must lie in [0, 8 nq], "
                    "state_init finite", name, d->n_state, d->n_aux);
    if ((d->flags & FOP_LAW_APPLIED_TORQUE) && d->n_state < d->nq)
        return fail(FOP_ERR_ROBOT, "law %s: FOP_LAW_APPLIED_TORQUE needs the first nq = %d state "
                    "values (the applied torque), n_state is %d", name, d->nq, d->n_state);
    if (!d->torque.eval) return fail(FOP_ERR_ROBOT, "law %s: function torque is missing", name);
    if (d->n_aux > 0 && !d->surface.eval)
        return fail(FOP_ERR_ROBOT, "law %s: aux values need a surface function", name);
    bool plain_rows = false;
    for (int j = 0; j < d->n_rows; ++j) plain_rows |= (d->rows[j].flags & FOP_PARAM_PLAIN_ZERO) != 0;
    if (plain_rows != (d->torque_plain.eval != nullptr))
        return fail(FOP_ERR_ROBOT, "law %s: a torque_plain function and PLAIN_ZERO rows go "
                    "together (%s without %s)", name,
                    plain_rows ? "PLAIN_ZERO rows" : "torque_plain",
                    plain_rows ? "torque_plain" : "PLAIN_ZERO rows");
    for (const Spec &s : kSpecs) {
        if (!((d->*(s.fn)).eval)) continue;
        int st = check_function(d, s);
        if (st != FOP_OK) return st;
    }
    double defaults[FOP_MAX_LAW_VALUES];
    for (int j = 0; j < d->n_rows; ++j)
        for (int i = 0; i < d->rows[j].size; ++i)
            defaults[d->rows[j].offset + i] = d->rows[j].default_value;
    if (law_params_check(d, defaults, d->n_values) != FOP_OK) {
        char why[256];
        std::snprintf(why, sizeof why, "%s", fop_last_error());
        return fail(FOP_ERR_ROBOT, "law %s: its defaults fail its own table: %s", name, why);
    }
    return FOP_OK;
}

const fop_law_desc *builtin_law_for(const fop_robot *robot, const char *name) {
    // A law descriptor belongs to the robot whose content hash it records (any robot made
    // from the same descriptor has it).
    const char *hash = robot->desc->content_hash;
    for (int i = 0; i < fopgen_n_builtin_laws; ++i) {
        const fop_law_desc *d = fopgen_builtin_laws[i]();
        if (std::strcmp(d->name, name) == 0 && std::strcmp(d->robot_hash, hash) == 0) return d;
    }
    for (int i = 0; i < fopgen_n_arm_laws; ++i) {
        const fop_law_desc *d = fopgen_arm_laws[i]();
        if (std::strcmp(d->name, name) == 0 && std::strcmp(d->robot_hash, hash) == 0) return d;
    }
    return nullptr;
}

}  // namespace fop

namespace {
const fop_law_param *row_at(const fop_law_desc *d, int j) {
    return d && j >= 0 && j < d->n_rows ? &d->rows[j] : nullptr;
}
}  // namespace

extern "C" {

const fop_law_desc *fop_law_builtin(const char *name) {
    if (!name) return nullptr;
    for (int i = 0; i < fopgen_n_builtin_laws; ++i) {
        const fop_law_desc *d = fopgen_builtin_laws[i]();
        if (std::strcmp(d->name, name) == 0) return d;
    }
    return nullptr;
}

const fop_law_desc *fop_law_builtin_for(const fop_robot *robot, const char *name) {
    if (!robot || !name) return nullptr;
    return fop::builtin_law_for(robot, name);
}

int fop_law_builtin_count(void) { return fopgen_n_builtin_laws; }

const fop_law_desc *fop_law_builtin_at(int i) {
    return i >= 0 && i < fopgen_n_builtin_laws ? fopgen_builtin_laws[i]() : nullptr;
}

int fop_law_check(const fop_law_desc *law) {
    fop::clear_last_error();
    return fop::law_check(law);
}

const char *fop_law_name(const fop_law_desc *d) { return d ? d->name : nullptr; }
int fop_law_n_params(const fop_law_desc *d) { return d ? d->n_rows : 0; }
int fop_law_n_values(const fop_law_desc *d) { return d ? d->n_values : 0; }

int fop_law_param_index(const fop_law_desc *d, const char *name) {
    if (!d || !name) return -1;
    for (int j = 0; j < d->n_rows; ++j)
        if (std::strcmp(d->rows[j].name, name) == 0) return j;
    return -1;
}

const char *fop_law_param_name(const fop_law_desc *d, int j) {
    const fop_law_param *r = row_at(d, j);
    return r ? r->name : nullptr;
}
int fop_law_param_size(const fop_law_desc *d, int j) {
    const fop_law_param *r = row_at(d, j);
    return r ? r->size : 0;
}
double fop_law_param_default(const fop_law_desc *d, int j) {
    const fop_law_param *r = row_at(d, j);
    return r ? r->default_value : NAN;
}
int fop_law_param_bounds(const fop_law_desc *d, int j, double *lower, double *upper,
                         int *flags) {
    const fop_law_param *r = row_at(d, j);
    if (!r) return FOP_ERR_CONFIG;
    if (lower) *lower = r->lower;
    if (upper) *upper = r->upper;
    if (flags) *flags = r->flags;
    return FOP_OK;
}
const char *fop_law_param_unit(const fop_law_desc *d, int j) {
    const fop_law_param *r = row_at(d, j);
    return r ? r->unit : nullptr;
}
const char *fop_law_param_doc(const fop_law_desc *d, int j) {
    const fop_law_param *r = row_at(d, j);
    return r ? r->doc : nullptr;
}

int fop_law_defaults(const fop_law_desc *d, double *out, int n_out) {
    fop::clear_last_error();
    if (!d || !out) return fop::fail(FOP_ERR_NULL, "fop_law_defaults: NULL argument");
    if (n_out < d->n_values)
        return fop::fail(FOP_ERR_SIZE, "fop_law_defaults: law %s has %d values, out holds %d",
                         d->name, d->n_values, n_out);
    for (int j = 0; j < d->n_rows; ++j)
        for (int i = 0; i < d->rows[j].size; ++i) out[d->rows[j].offset + i] = d->rows[j].default_value;
    return FOP_OK;
}

int fop_law_params_check(const fop_law_desc *law, const double *p, int n) {
    fop::clear_last_error();
    if (!law) return fop::fail(FOP_ERR_NULL, "fop_law_params_check: law is NULL");
    return fop::law_params_check(law, p, n);
}

}  // extern "C"
