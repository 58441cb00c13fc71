"""A closed loop advanced in chunks (``fop_loop_create`` / ``fop_loop_advance``): long runs
in bounded memory, the same samples, bit for bit, as one :func:`foptsmc.simulate` call."""
from __future__ import annotations

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import check_memory, integer
from .controller import create_c_controller, default_mbar_used
from .errors import FoptsmcError, check_create, raise_for_status
from .loop_options import UNSET, LoopOptions
from .simulate import (LOGGED, SimulationResult, _is_mujoco, create_c_plant, log_bytes,
                       scenario)


class Loop:
    """One run of :func:`foptsmc.simulate`'s scenario (same arguments, C backend; the loop
    options as keywords or ``options=``, see :class:`foptsmc.LoopOptions`), advanced chunk
    by chunk::

        loop = foptsmc.Loop(t_final=1000.0, log_every=100, torque_limit=...)
        while not loop.done:
            chunk = loop.advance(1_000_000)   # 100 s of samples, 10 000 logged
            ...                               # reduce or store the chunk

    :meth:`advance` returns a :class:`SimulationResult` of the logged samples of the
    chunk (``saturation``: fractions over the chunk's samples); :meth:`state` is the
    state at the next sample.  Memory is the chunk's, whatever the run's length.
    """

    def __init__(self, controller: str = "foptsmc", t_final: float = UNSET,
                 dt: float = UNSET, q0=None, qd0=None, params=None, substeps: int = UNSET,
                 fractional: dict | None = UNSET, robot=None, trajectory=None, *,
                 torque_limit=UNSET, disturbance_scale: float = UNSET, noise_std=UNSET,
                 quantization=UNSET, seed=UNSET, log_every: int = UNSET, plant=UNSET,
                 options: LoopOptions | None = None):
        options = LoopOptions.merge(options, "Loop()", t_final=t_final, dt=dt,
                                    substeps=substeps, fractional=fractional,
                                    torque_limit=torque_limit,
                                    disturbance_scale=disturbance_scale,
                                    noise_std=noise_std, quantization=quantization,
                                    seed=seed, log_every=log_every, plant=plant)
        self._sc = sc = scenario(robot, trajectory, q0, qd0, options)
        self.options = options
        self.controller = controller
        self._ctl, self.params = create_c_controller(controller, params, sc.dt,
                                                     sc.fractional, sc.robot)
        #: The default M_bar of a TDE law given none (foptsmc.mbar.MbarDefault), else None.
        self.m_bar_default = default_mbar_used(self.params, sc.robot)
        cfg, self._keep = sc.c_config()
        out = ffi.new("fop_loop **")
        self._mujoco = None
        if _is_mujoco(sc.plant):  # MuJoCo's mj_step as the plant (foptsmc.MujocoPlant)
            self._plant, self._mujoco = sc.plant.create(sc.robot, sc.dt)
            check_create(lib.fop_loop_create_ops(self._ctl, sc.plant.ops(self._plant), cfg,
                                                 out))
        else:
            self._plant = create_c_plant(sc.plant, sc.disturbance_scale)
            check_create(lib.fop_loop_create(self._ctl, self._plant, cfg, out))
        self._ptr = ffi.gc(out[0], lib.fop_loop_destroy)
        self.seed = sc.io.seed
        # The guarantee monitor accumulates over the chunks (the FoPtSMC laws).
        from . import guarantee
        self._monitor = None
        self.guarantee_reason = guarantee.reason_none(controller)
        if guarantee.monitored(controller):
            self._monitor = guarantee.new_monitor(self.params, sc.robot, sc.dt)

    @property
    def position(self) -> int:
        """Samples processed so far."""
        return int(lib.fop_loop_position(self._ptr))

    @property
    def length(self) -> int:
        """Samples of the whole run."""
        return int(lib.fop_loop_length(self._ptr))

    @property
    def failed(self) -> bool:
        """True once a failure inside the run (a non-finite state or torque) has stopped
        the loop: :meth:`advance` then raises :class:`FoptsmcError` again."""
        return bool(lib.fop_loop_failed(self._ptr))

    @property
    def done(self) -> bool:
        """True when every sample has been processed, or the loop has :attr:`failed`
        (so that ``while not loop.done`` ends)."""
        return self.position >= self.length or self.failed

    def state(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(t, q, qd) at the next sample to process (the last one once done)."""
        n = self._sc.robot.n
        t = ffi.new("double *")
        q, qd = np.empty(n), np.empty(n)
        check_create(lib.fop_loop_state(self._ptr, t, as_ptr(q), as_ptr(qd)))
        return float(t[0]), q, qd

    def advance(self, samples: int) -> SimulationResult:
        """Process the next ``samples`` samples (fewer at the end) and return the logged
        ones."""
        sc = self._sc
        samples = integer(samples, "samples", 0, 2**62)
        if self.failed:
            message = ffi.string(lib.fop_loop_error(self._ptr)).decode()
            raise FoptsmcError(f"the loop failed earlier and cannot go on ({message})",
                               lib.FOP_ERR_NUMERIC)
        every, k0, nq = sc.log_every, self.position, sc.robot.n
        m = min(samples, self.length - k0)
        due = 0 if m <= 0 else (k0 + m - 1) // every - (k0 + every - 1) // every + 1
        check_memory(log_bytes(due, nq), f"Loop.advance({samples}): {due} logged samples")
        out = {name: np.zeros((due, nq)) for name in LOGGED}
        t = np.zeros(due)
        log = ffi.new("fop_log *")
        log.capacity = due
        log.t = as_ptr(t)
        for name in LOGGED:
            setattr(log, name, as_ptr(out[name]))
        if self._monitor is not None:
            log.monitor = self._monitor
        done, written = ffi.new("long long *"), ffi.new("long long *")
        status = lib.fop_loop_advance(self._ptr, samples, log, done, written)
        raise_for_status(status, lib.fop_loop_error(self._ptr))
        sat = np.array([log.saturated[i] for i in range(nq)], dtype=float)
        return SimulationResult(t=t, controller=self.controller, backend="c", dt=sc.dt,
                                params=self.params, robot=sc.robot.name,
                                trajectory=sc.trajectory.kind,
                                saturation=sat / max(int(done[0]), 1), seed=sc.io.seed,
                                log_every=every, plant=sc.plant.name,
                                options=dict(sc.options(), **({"mujoco": self._mujoco}
                                                              if self._mujoco else {}),
                                             **({"m_bar": self.m_bar_default.to_dict()}
                                                if self.m_bar_default else {})),
                                guarantee=self.guarantee,
                                guarantee_reason=self.guarantee_reason, loop_options=sc.loop,
                                **{k: out[k] for k in LOGGED})

    @property
    def guarantee(self):
        """The monitor's verdict over the samples processed so far (the FoPtSMC laws of
        :data:`foptsmc.guarantee.MONITORED`; else None, and :attr:`guarantee_reason` says
        why): ``held`` needs the run to have reached T1 + T2."""
        if self._monitor is None or self.position == 0:
            return None
        from . import guarantee
        return guarantee.from_monitor(self._monitor, self._sc.robot,
                                      (self.position - 1) * self._sc.dt)

    def __repr__(self) -> str:
        return (f"Loop({self.controller!r}, robot={self._sc.robot.name!r}, "
                f"{self.position}/{self.length} samples)")
