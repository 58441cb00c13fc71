// Side-by-side timing of one robot's generated dynamics and, when built with Pinocchio,
// Pinocchio's algorithms on the same states, in one process (`foptsmc bench`'s Pinocchio
// part; see CMakeLists.txt beside this file).
//
//   fop_pin_bench STATES ROBOT_LIBRARY DESCRIPTOR_GETTER [PINOCCHIO_MODEL.bin]
//
// STATES: int64 K, n; K records of 4 n doubles (q, qd, tau, a); written by
// bench_pinocchio.py.  ROBOT_LIBRARY: a generated robot package (libfoptsmc_robot_<name>.so)
// whose DESCRIPTOR_GETTER (fop_robot_desc_<name>) is passed to fop_robot_create of the
// libfoptsmc this program is linked with.  The Pinocchio model is the one the Python
// bindings built from the same URDF (Model::saveToBinary).
//
// Timed, per state (ns): the generated inverse dynamics (M a + h: for URDF arms one
// Newton-Euler pass, what the laws call), M + h (the generated mass and bias), one
// plant evaluation (the generated plant function: (M, force) or qdd), the plant step
// (fop_plant_step: RK4, 4 plant evaluations and, for (M, force), 4 solves); Pinocchio's
// rnea(q, qd, a), crba(q) + nonLinearEffects(q, qd) and aba(q, qd, tau).  Method as
// fop_bench_breakdown's: the states in groups of 16, each group timed with CLOCK_MONOTONIC,
// the parts interleaved round by round (so machine noise hits them alike), the median over
// all groups of the group's time / 16.  Prints one JSON object.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "foptsmc.h"

#ifdef FOP_WITH_PINOCCHIO
#include <pinocchio/multibody.hpp>  // Pinocchio 4's layout (Model, Data)
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/serialization.hpp>  // Model::loadFromBinary
#endif

namespace {

long long now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int fail(const std::string &what) {
    std::fprintf(stderr, "fop_pin_bench: %s\n", what.c_str());
    return 1;
}

// A generated function called directly (scratch sized from its work()).
struct Call {
    const fop_function *f = nullptr;
    std::vector<const double *> arg;
    std::vector<double *> res;
    std::vector<long long> iw;
    std::vector<double> w;
    explicit Call(const fop_function &fn) : f(&fn) {
        long long sa = 0, sr = 0, si = 0, sw = 0;
        fn.work(&sa, &sr, &si, &sw);
        arg.resize(static_cast<size_t>(sa) + 1);
        res.resize(static_cast<size_t>(sr) + 1);
        iw.resize(static_cast<size_t>(si) + 1);
        w.resize(static_cast<size_t>(sw) + 1);
    }
    int operator()(std::initializer_list<const double *> in, std::initializer_list<double *> out) {
        size_t k = 0;
        for (const double *a : in) arg[k++] = a;
        k = 0;
        for (double *r : out) res[k++] = r;
        return f->eval(arg.data(), res.data(), iw.data(), w.data(), 0);
    }
};

}  // namespace

int main(int argc, char **argv) {
    if (argc < 4) return fail("usage: fop_pin_bench STATES ROBOT_LIBRARY GETTER [MODEL.bin]");
    FILE *fp = std::fopen(argv[1], "rb");
    if (!fp) return fail(std::string("cannot open ") + argv[1]);
    int64_t head[2] = {0, 0};
    if (std::fread(head, sizeof(int64_t), 2, fp) != 2 || head[0] < 16 || head[0] > 1000000 ||
        head[1] < 1 || head[1] > FOP_MAX_JOINTS) {
        std::fclose(fp);
        return fail("bad states header");
    }
    const int K = static_cast<int>(head[0]) / 16 * 16, n = static_cast<int>(head[1]);
    std::vector<double> st(static_cast<size_t>(head[0]) * 4 * n);
    const bool read_ok = std::fread(st.data(), sizeof(double), st.size(), fp) == st.size();
    std::fclose(fp);
    if (!read_ok) return fail("short states file");
    auto q = [&](int k) { return st.data() + static_cast<size_t>(k) * 4 * n; };
    auto qd = [&](int k) { return q(k) + n; };
    auto tau = [&](int k) { return q(k) + 2 * n; };
    auto acc = [&](int k) { return q(k) + 3 * n; };

    void *handle = dlopen(argv[2], RTLD_NOW | RTLD_LOCAL);
    if (!handle) return fail(std::string("dlopen: ") + dlerror());
    using Getter = const fop_robot_desc *(*)(void);
    auto getter = reinterpret_cast<Getter>(dlsym(handle, argv[3]));
    if (!getter) return fail(std::string("no symbol ") + argv[3]);
    const fop_robot_desc *desc = getter();
    fop_robot *robot = nullptr;
    fop_plant *plant = nullptr;
    if (fop_robot_create(desc, &robot) != FOP_OK) return fail(fop_last_error());
    if (fop_robot_nq(robot) != n) return fail("the states' n differs from the robot's");
    if (fop_plant_create_for(robot, &plant) != FOP_OK) return fail(fop_last_error());
    const bool forward = desc->plant.n_out() == 1;

    Call inverse(desc->inverse_dynamics), mass(desc->mass), bias(desc->bias),
        plant_fn(desc->plant);
    std::vector<double> out_m(static_cast<size_t>(n) * n), out_v(n), pp(8, 0.0);
    pp[0] = 1.0;  // disturbance scale
    double sink = 0.0;
    int status = 0;

    struct Part {
        const char *name;
        std::function<void(int)> body;
        std::vector<double> groups;
    };
    std::vector<Part> parts;
    parts.push_back({"generated_inverse_dynamics", [&](int k) {
                         status |= inverse({q(k), qd(k), acc(k)}, {out_v.data()});
                         sink += out_v[0];
                     }, {}});
    parts.push_back({"generated_mass_bias", [&](int k) {
                         status |= mass({q(k)}, {out_m.data()});
                         status |= bias({q(k), qd(k)}, {out_v.data()});
                         sink += out_m[0] + out_v[0];
                     }, {}});
    parts.push_back({"generated_plant_eval", [&](int k) {
                         const double t = 0.0;
                         status |= forward
                                       ? plant_fn({&t, q(k), qd(k), tau(k), pp.data()},
                                                  {out_v.data()})
                                       : plant_fn({&t, q(k), qd(k), tau(k), pp.data()},
                                                  {out_m.data(), out_v.data()});
                         sink += out_v[0];
                     }, {}});
    parts.push_back({"generated_plant_step", [&](int k) {
                         double qs[FOP_MAX_JOINTS], vs[FOP_MAX_JOINTS];
                         for (int i = 0; i < n; ++i) {
                             qs[i] = q(k)[i];
                             vs[i] = qd(k)[i];
                         }
                         status |= fop_plant_step(plant, qs, vs, tau(k), 1e-4, 1);
                         sink += qs[0];
                     }, {}});
#ifdef FOP_WITH_PINOCCHIO
    pinocchio::Model model;
    const bool with_pin = argc > 4;
    if (with_pin) {
        try {
            model.loadFromBinary(argv[4]);
        } catch (const std::exception &e) {
            return fail(std::string("Pinocchio model: ") + e.what());
        }
        if (model.nq != n || model.nv != n) return fail("the Pinocchio model's nq differs");
    }
    pinocchio::Data data(model);
    Eigen::VectorXd vq(n), vqd(n), vx(n);
    auto load = [&](int k, const double *x) {
        vq = Eigen::Map<const Eigen::VectorXd>(q(k), n);
        vqd = Eigen::Map<const Eigen::VectorXd>(qd(k), n);
        vx = Eigen::Map<const Eigen::VectorXd>(x, n);
    };
    if (with_pin) {
        parts.push_back({"pinocchio_rnea", [&](int k) {
                             load(k, acc(k));
                             sink += pinocchio::rnea(model, data, vq, vqd, vx)[0];
                         }, {}});
        parts.push_back({"pinocchio_crba_nle", [&](int k) {
                             load(k, acc(k));
                             sink += pinocchio::crba(model, data, vq)(0, 0);
                             sink += pinocchio::nonLinearEffects(model, data, vq, vqd)[0];
                         }, {}});
        parts.push_back({"pinocchio_aba", [&](int k) {
                             load(k, tau(k));
                             sink += pinocchio::aba(model, data, vq, vqd, vx)[0];
                         }, {}});
    }
#endif
    constexpr int G = 16, rounds = 60;
    for (auto &p : parts) {  // warm-up, and the checks of every call
        for (int k = 0; k < K; ++k) p.body(k);
        p.groups.reserve(static_cast<size_t>(rounds) * (K / G));
    }
    if (status != 0) return fail("a generated call or the plant step failed");
    for (int r = 0; r < rounds; ++r)
        for (auto &p : parts)
            for (int g = 0; g < K; g += G) {
                const long long t0 = now_ns();
                for (int k = g; k < g + G; ++k) p.body(k);
                p.groups.push_back(static_cast<double>(now_ns() - t0) / G);
            }
    if (status != 0 || !std::isfinite(sink)) return fail("a timed call failed");
    std::printf("{\"robot\": \"%s\", \"n\": %d, \"states\": %d, \"plant_form\": \"%s\", "
                "\"rounds\": %d, \"group\": %d, \"median_ns\": {",
                desc->name, n, K, forward ? "qdd" : "M, force", rounds, G);
    for (size_t i = 0; i < parts.size(); ++i) {
        auto &g = parts[i].groups;
        std::nth_element(g.begin(), g.begin() + g.size() / 2, g.end());
        std::printf("%s\"%s\": %.1f", i ? ", " : "", parts[i].name, g[g.size() / 2]);
    }
    std::printf("}}\n");
    fop_plant_destroy(plant);
    fop_robot_destroy(robot);
    return 0;
}
