/* What a user's controller image holds (the footprint images, docs/embedded.md): one
 * built-in arm (FOP_ONLY_ARM) and one law (FOP_ONLY_LAW), created with the generic API at
 * start-up, then stepped from "sensor" values (volatile: the compiler cannot fold them) --
 * no plant, no trajectory object, no stdio.  With -DFOPTSMC_MODEL_FUNCTIONS=OFF the arm's
 * model and plant functions are not linked.  It reports its step's instruction count,
 * the heap create took and the step's stack, so that RAM = .data + .bss (without the heap
 * arena and the stack section) + heap + stack is measured, not estimated. */
#include <stdint.h>

#include "board.h"
#include "foptsmc.h"

#define N FOP_MAX_JOINTS
volatile double sensor_q[N], sensor_qd[N], ref_q[N], ref_qd[N], ref_qdd[N];
volatile double actuator_tau[N];

int main(void) {
    board_counter_init();
    const fop_robot *robot = fop_robot_builtin(FOP_ONLY_ARM);
    const fop_law_desc *law = robot ? fop_law_builtin_for(robot, FOP_ONLY_LAW) : 0;
    fop_controller *c = 0;
    if (!law || fop_controller_create(robot, law, 0, 0, 1e-4, 0, &c) != FOP_OK) {
        board_puts("create failed\n");
        return 1;
    }
    const int n = fop_robot_nq(robot);
    const size_t heap = board_heap_used(), peak = board_heap_peak();
    board_heap_seal(1);
    double q[N], qd[N], qr[N], qdr[N], qddr[N], tau[N];
    double insns = 0;
    size_t stack = 0;
    for (int k = 0; k < 100; ++k) {
        for (int i = 0; i < n; ++i) {
            q[i] = sensor_q[i] + 0.01 * (i + 1) + 1e-4 * k;
            qd[i] = sensor_qd[i];
            qr[i] = ref_q[i];
            qdr[i] = ref_qd[i];
            qddr[i] = ref_qdd[i];
        }
        if (k == 1) board_stack_paint();
        const uint32_t t0 = board_ticks();
        const int s = fop_controller_step(c, q, qd, qr, qdr, qddr, tau, 0);
        const uint32_t t1 = board_ticks();
        if (k == 1) stack = board_stack_used();
        if (s != FOP_OK) {
            board_puts("step failed\n");
            return 1;
        }
        insns += board_insns(t0, t1);
        for (int i = 0; i < n; ++i) actuator_tau[i] = tau[i];
    }
    board_heap_seal(0);
    board_puts("user_image " FOP_ONLY_ARM " " FOP_ONLY_LAW " insns ");
    board_put_fixed(insns / 100, 0);
    board_puts(" heap_create ");
    board_put_long((long long)heap);
    board_puts(" heap_peak ");
    board_put_long((long long)peak);
    board_puts(" stack_step ");
    board_put_long((long long)stack);
    board_puts("\nresult ok\n");
    return 0;
}
