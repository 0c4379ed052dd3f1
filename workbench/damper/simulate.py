"""Simulate batches of dampers under an excitation: the public entry point of the evaluator.

``simulate(designs, excitation, solver=...)`` returns arrays of shape (designs, samples). Solvers:

- ``"dynamic"`` (default): the two-chamber model (:mod:`workbench.damper.chambers`): annulus and
  bore chamber pressures with the piston and foot check valves, compressible oil, implicit BDF2;
- ``"dynamic_single_pressure"``: the paper's own form, one chamber pressure whose loaded area
  switches on the sign of v (eqs. 1-2), compressible oil, implicit BDF2 (:mod:`workbench.damper.solvers`);
- ``"quasi_static"``: one pressure, no storage (solves the flow balance at each sample).

Every model runs by default on a kernel with designs in the vector unit's lanes
(:mod:`workbench.damper.lanes`, :mod:`workbench.damper.lanes_single`); ``kernel="scalar"`` runs the
one-design-at-a-time kernels they are checked against. Large
batches are evaluated in chunks of designs (bounded memory, results independent of the chunk
size); :func:`map_chunks` reduces each chunk to per-design figures without keeping the histories.
"""

from __future__ import annotations

import dataclasses
import mmap
import sys
from collections.abc import Callable
from functools import cached_property

import numpy as np
import pandas as pd

from workbench.damper import model, solvers
from workbench.damper.design import DamperDesigns
from workbench.damper.linear import LinearDampers
from workbench.errors import InputError
from workbench.excitation import Excitation

_HUGE = 4 << 20  # [bytes] outputs above this size are backed by transparent huge pages where offered
_POOL_BYTES = 2 << 30  # [bytes] released output buffers kept for reuse (see _empty)
_POOL: list[mmap.mmap] = []


def _empty(shape) -> np.ndarray:
    """An uninitialised float array; large ones on anonymous memory advised for huge pages, and
    reused once the result that held them is gone.

    The kernels write every element once, so the cost of a large output is its first touch: on
    this machine (a virtual machine) ~1.4 s for 640 MB of 4 KB pages, 0.1 s with 2 MB pages, and
    still 0.3-0.6 s of system time per 320 MB of fresh huge pages, against none for memory touched
    before (measured, workbench/damper/NOTES.md). So a buffer whose arrays have all been freed is kept (up to
    ``_POOL_BYTES`` in all) and handed to the next output of the same size.
    """
    size = int(np.prod(shape)) * 8
    if size < _HUGE or not hasattr(mmap, "MADV_HUGEPAGE"):
        return np.empty(shape)
    for buf in _POOL:
        # referenced only by the pool (and this call's argument): no array uses it any more
        if len(buf) == size and sys.getrefcount(buf) <= 3:
            return np.frombuffer(buf, dtype=float).reshape(shape)
    buf = mmap.mmap(-1, size, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    try:
        buf.madvise(mmap.MADV_HUGEPAGE)
    except OSError:  # not offered by this kernel: 4 KB pages, as np.empty
        pass
    while _POOL and sum(len(b) for b in _POOL) + size > _POOL_BYTES:
        _POOL.pop(0)  # the oldest leaves the pool (freed with its last array)
    if size <= _POOL_BYTES:
        _POOL.append(buf)
    return np.frombuffer(buf, dtype=float).reshape(shape)


SOLVERS = ("dynamic", "dynamic_single_pressure", "quasi_static")
SINGLE_PRESSURE = ("dynamic_single_pressure", "quasi_static")
DEFAULT_FRICTION_VELOCITY = 1e-3  # [m/s] tanh regularisation of the friction sign (dynamic runs)


@dataclasses.dataclass
class SimulationResult:
    """Time histories of a batch: every array has shape (designs, samples)."""

    designs: DamperDesigns | LinearDampers
    excitation: Excitation
    solver: str
    pressure: np.ndarray
    force: np.ndarray
    converged: np.ndarray
    newton_iterations: np.ndarray
    #: two-chamber model only (None otherwise): Newton iterations summed over the steps, samples with
    #: a chamber on the cavitation floor
    newton_iterations_total: np.ndarray | None = None
    floor_samples: np.ndarray | None = None
    #: the chamber histories as stored (see the properties), and the call that computes them on first
    #: access when the simulation did not store them
    chamber_histories: tuple[np.ndarray, np.ndarray] | None = dataclasses.field(default=None, repr=False)
    chambers_on_request: Callable[[], tuple[np.ndarray, np.ndarray]] | None = dataclasses.field(default=None,
                                                                                              repr=False)

    def _chambers(self) -> tuple[np.ndarray, np.ndarray] | None:
        if self.chamber_histories is None and self.chambers_on_request is not None:
            self.chamber_histories = self.chambers_on_request()
            self.chambers_on_request = None
        return self.chamber_histories

    @property
    def pressure_extension(self) -> np.ndarray | None:
        """Two chambers: the annulus (extension) chamber's gauge pressure [Pa], (designs, samples);
        None for the single-pressure models and for a run with ``keep_chambers=False``. Computed on first
        access (the same simulation again, storing both chambers) when the call did not store it."""
        ch = self._chambers()
        return None if ch is None else ch[0]

    @property
    def pressure_compression(self) -> np.ndarray | None:
        """Two chambers: the bore (compression) chamber's gauge pressure [Pa], as ``pressure_extension``."""
        ch = self._chambers()
        return None if ch is None else ch[1]

    @property
    def two_chamber(self) -> bool:
        return self.chamber_histories is not None or self.chambers_on_request is not None

    @property
    def n(self) -> int:
        return self.pressure.shape[0]

    @property
    def t(self) -> np.ndarray:
        return np.broadcast_to(self.excitation.t, self.pressure.shape)

    @property
    def x(self) -> np.ndarray:
        return np.broadcast_to(self.excitation.x, self.pressure.shape)

    @property
    def v(self) -> np.ndarray:
        return np.broadcast_to(self.excitation.v, self.pressure.shape)

    @cached_property
    def flows(self) -> dict[str, np.ndarray]:
        """Flow through each path [m^3/s], (designs, samples) each.

        Single pressure: see :func:`workbench.damper.model.flows`. Two chambers: the paths of
        :data:`workbench.damper.chambers.FLOW_NAMES` (each positive in its named direction), the
        displaced flows ``displaced_annulus = A_ann v`` and ``displaced_bore = -A_bore v`` (the
        chambers' ``-dV/dt``), and ``storage_annulus``, ``storage_bore``: the net inflow of each
        chamber, i.e. what its oil stores by compressibility, eq. (8).
        """
        if isinstance(self.designs, LinearDampers):
            raise InputError("a linear damper has no flow paths")
        if self.solver == "dynamic" and not self.two_chamber:
            raise InputError("this two-chamber result was simulated with keep_chambers=False: no chamber "
                             "pressures to compute the flows from")
        if not self.two_chamber:
            return model.flows(self.designs, self.excitation.x, self.excitation.v, self.pressure)
        from workbench.damper import chambers

        ds, ex = self.designs, self.excitation
        consts = model.design_constants(ds)
        q = chambers.path_flows(ex.v, model.extension_orifice_coefficient(ds, ex.x), consts,
                                self.pressure_extension, self.pressure_compression)
        q["displaced_annulus"] = consts[:, model.IDX["A_ann"], None] * ex.v
        q["displaced_bore"] = -consts[:, model.IDX["A_bore"], None] * ex.v
        q["storage_annulus"] = (q["displaced_annulus"] - q["d0"] - q["rod"] + q["check"] - q["leak_seal"]
                                - q["leak_annulus"] - q["relief_annulus"])
        q["storage_bore"] = (q["displaced_bore"] + q["rod"] - q["check"] + q["foot"] + q["leak_seal"]
                             - q["valve"] - q["leak_bore"] - q["relief_bore"])
        return q

    def dissipated_energy(self, mask: np.ndarray | None = None) -> np.ndarray:
        """``integral F v dt`` [J] per design over the masked samples (trapezoidal rule)."""
        from workbench.damper.metrics import columns

        mask = self.excitation.last_cycle() if mask is None else mask
        t = self.excitation.t[mask]
        # the trapezoidal rule as weights: one matrix-vector product, no (designs, samples) temporary
        w = np.zeros(len(t))
        dt = np.diff(t)
        w[:-1] += 0.5 * dt
        w[1:] += 0.5 * dt
        return columns(self.force, mask) @ (w * self.excitation.v[mask])

    def loop_area(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Area of the F-x loop ``oint F dx`` [J] per design (trapezoidal rule in x)."""
        mask = self.excitation.last_cycle() if mask is None else mask
        return np.trapezoid(self.force[:, mask], self.excitation.x[mask], axis=1)

    def to_frame(self, designs=None) -> pd.DataFrame:
        """Tidy long form: one row per (design, sample) with t, x, v, pressure, force."""
        idx = np.arange(self.n) if designs is None else np.atleast_1d(designs)
        m = self.excitation.samples
        return pd.DataFrame({
            "design": np.repeat(idx, m),
            "t_s": np.tile(self.excitation.t, len(idx)),
            "x_m": np.tile(self.excitation.x, len(idx)),
            "v_m_s": np.tile(self.excitation.v, len(idx)),
            "pressure_Pa": self.pressure[idx].ravel(),
            "force_N": self.force[idx].ravel(),
        })

    def stroke_peaks(self) -> pd.DataFrame:
        """Peak force of every stroke of every design (tidy): design, stroke, direction, peak, x at peak.

        A stroke is a run of samples with one sign of the velocity; the peak is the largest |F|.
        """
        v = self.excitation.v
        eps = 1e-9 * self.excitation.velocity_amplitude
        sign = np.where(v > eps, 1, np.where(v < -eps, -1, 0))
        moving = np.flatnonzero(sign != 0)
        breaks = np.flatnonzero(np.diff(sign[moving]) != 0) + 1
        rows = []
        for k, seg in enumerate(np.split(moving, breaks)):
            f = self.force[:, seg] * sign[seg[0]]
            j = np.argmax(f, axis=1)
            rows.append(pd.DataFrame({
                "design": np.arange(self.n), "stroke": k,
                "direction": "extension" if sign[seg[0]] > 0 else "compression",
                "peak_force_N": f[np.arange(self.n), j] * sign[seg[0]],
                "x_at_peak_m": self.excitation.x[seg][j], "converged": self.converged}))
        return pd.concat(rows, ignore_index=True).sort_values(["design", "stroke"], ignore_index=True)

    def loop_frame(self, design: int = 0) -> pd.DataFrame:
        """The F-x loop of one design over the last cycle (tidy): x, v, force, branch."""
        m = self.excitation.last_cycle()
        v = self.excitation.v[m]
        return pd.DataFrame({"x_m": self.excitation.x[m], "v_m_s": v, "force_N": self.force[design, m],
                             "branch": np.where(v >= 0, "extension", "compression")})

    def flows_frame(self, design: int = 0) -> pd.DataFrame:
        """Tidy flows of one design: t and each path [m^3/s]."""
        f = self.flows
        return pd.DataFrame({"t_s": self.excitation.t, **{f"q_{k}_m3_s": f[k][design] for k in f}})


def _check(designs, excitation, solver):
    if solver not in SOLVERS:
        raise InputError(f"solver must be one of {SOLVERS}, got {solver!r}")
    if not isinstance(excitation, Excitation):
        raise InputError(f"excitation must be a workbench.excitation.Excitation, got {type(excitation).__name__}")
    if isinstance(designs, DamperDesigns):
        s_a = designs.params["s_a"]
        reach = np.max(np.abs(excitation.x))
        if (reach > s_a / 2 + 1e-12).any():
            i = int(np.argmax(reach > s_a / 2 + 1e-12))
            raise InputError(f"excitation reaches |x| = {reach:.6g} m, beyond the stroke s_a/2 = {s_a[i] / 2:.6g} m "
                             f"of design {i}")


def simulate(designs: DamperDesigns | LinearDampers, excitation: Excitation, solver: str = "dynamic", *,
             chunk_size: int = 2048, friction_velocity: float = DEFAULT_FRICTION_VELOCITY,
             keep_chambers: bool | None = None, last_cycle_only: bool = False,
             kernel: str = "lanes") -> SimulationResult:
    """Chamber pressure and force of every design under ``excitation``.

    Parameters
    ----------
    designs : DamperDesigns or LinearDampers
        A batch (:func:`make_batch`) [SI] or :class:`LinearDampers` (damping ``C`` [N s/m]).
    excitation : Excitation
        Displacement [m] and velocity [m/s] at the sample times [s]
        (:func:`workbench.excitation.sinusoid` or another :class:`Excitation`).
    solver : {"dynamic", "dynamic_single_pressure", "quasi_static"}
        Model [-]: two chambers with check valves, compressible oil, implicit BDF2 ("dynamic"); the
        paper's one-pressure form, compressible oil ("dynamic_single_pressure"); or no storage term.
    chunk_size : int
        Designs per compiled-kernel call [-] (bounds the temporary memory).
    friction_velocity : float
        Regularisation velocity of the friction sign in dynamic runs [m/s].
    keep_chambers : bool or None
        Two chambers only [-]: True stores each chamber's pressure history (needed by ``flows`` and the
        per-chamber metrics); False keeps the higher one as ``pressure`` only; None (default) stores
        the force and the higher pressure, and computes the chamber histories if they are asked for
        (the same simulation again): a first call pays for the memory it fills.
    last_cycle_only : bool
        Store the histories of the excitation's last cycle only [-] (what the metric catalogue reads);
        the result's ``excitation`` is then that last cycle. For metrics-only runs (sensitivity,
        search) of multi-cycle excitations.
    kernel : {"lanes", "scalar"}
        The compiled pass with designs in the vector unit's lanes (:mod:`workbench.damper.lanes`,
        :mod:`workbench.damper.lanes_single`) or one design at a time (the reference; results agree to
        ~1e-12 of the peak) [-].

    Returns
    -------
    SimulationResult
        ``t`` [s], ``x`` [m], ``v`` [m/s], ``pressure`` [Pa gauge], ``force`` [N, tension positive] of
        shape (designs, samples) and a per-design ``converged`` flag (False where a Newton solve did
        not converge). With two chambers ``pressure`` is the higher of the two chamber pressures (the
        note's high-pressure chamber), and ``pressure_extension``, ``pressure_compression`` hold each
        chamber's [Pa gauge] (computed on first access by default, see ``keep_chambers``).

    Notes
    -----
    Continuity of eqs. (3)-(4), (8) with the flows of eqs. (10)-(18) and the force of eqs. (1)-(2),
    per chamber for the two-chamber model (design note).
    """
    _check(designs, excitation, solver)
    if kernel not in ("lanes", "scalar"):
        raise InputError(f"kernel must be 'lanes' or 'scalar', got {kernel!r}")
    j0 = int(np.argmax(excitation.last_cycle())) if last_cycle_only else 0
    stored = _trimmed(excitation, j0)
    if isinstance(designs, LinearDampers):
        F = designs.force(stored.v)
        n = len(designs)
        return SimulationResult(designs, stored, solver, np.zeros_like(F), F, np.ones(n, bool), np.zeros(n, int))
    n, m = len(designs), excitation.samples - j0
    if solver == "dynamic":
        res = _simulate_two_chamber(designs, excitation, chunk_size, friction_velocity, bool(keep_chambers), j0,
                                    stored, kernel)
        if keep_chambers is None:
            def rerun():
                full = simulate(designs, excitation, solver, chunk_size=chunk_size, friction_velocity=friction_velocity,
                                keep_chambers=True, last_cycle_only=last_cycle_only, kernel=kernel)
                return full.chamber_histories
            res.chambers_on_request = rerun
        return res
    P, F = _empty((n, m)), _empty((n, m))
    ok = np.empty(n, dtype=bool)
    it_max, it_sum = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    dynamic = solver != "quasi_static"
    fsign = np.tanh(excitation.v / friction_velocity) if dynamic else np.sign(excitation.v)
    for lo in range(0, n, chunk_size):
        part = designs[lo:lo + chunk_size]
        sl = slice(lo, lo + len(part))
        r = solvers.history(excitation.t, excitation.x, excitation.v, fsign, part, dynamic=dynamic, store_from=j0,
                            out={"P": P[sl], "F": F[sl]}, kernel=kernel)
        ok[sl], it_max[sl], it_sum[sl] = r["converged"], r["iterations_max"], r["iterations_total"]
    return SimulationResult(designs, stored, solver, P, F, ok, it_max, newton_iterations_total=it_sum)


def _trimmed(excitation: Excitation, j0: int) -> Excitation:
    """The excitation from sample j0 on (one cycle when j0 starts the last one)."""
    if j0 == 0:
        return excitation
    return dataclasses.replace(excitation, t=excitation.t[j0:], x=excitation.x[j0:], v=excitation.v[j0:],
                               label=f"{excitation.label}, last cycle", cycles=1)


def _simulate_two_chamber(designs: DamperDesigns, excitation: Excitation, chunk_size: int,
                          friction_velocity: float, keep_chambers: bool = True, j0: int = 0,
                          stored: Excitation | None = None, kernel: str = "lanes") -> SimulationResult:
    from workbench.damper import chambers

    n, m = len(designs), excitation.samples - j0
    P, F = _empty((n, m)), _empty((n, m))
    Pe, Pc = (_empty((n, m)), _empty((n, m))) if keep_chambers else (None, None)
    ok = np.empty(n, dtype=bool)
    it_max, it_sum, floor = (np.empty(n, dtype=np.int64) for _ in range(3))
    fsign = np.tanh(excitation.v / friction_velocity)  # shared by every design
    for lo in range(0, n, chunk_size):
        part = designs[lo:lo + chunk_size]
        sl = slice(lo, lo + len(part))
        # rows of a C-ordered array are contiguous: the kernel writes into the outputs directly
        out = {"P": P[sl], "F": F[sl], "Pe": Pe[sl] if keep_chambers else None,
               "Pc": Pc[sl] if keep_chambers else None}
        r = chambers.pressure_history(excitation.t, excitation.x, excitation.v, fsign, part,
                                      keep_chambers=keep_chambers, store_from=j0, out=out, kernel=kernel)
        ok[sl], it_max[sl], it_sum[sl], floor[sl] = (r["converged"], r["iterations_max"], r["iterations_total"],
                                                     r["floor_samples"])
    return SimulationResult(designs, stored if stored is not None else excitation, "dynamic", P, F, ok, it_max,
                            newton_iterations_total=it_sum, floor_samples=floor,
                            chamber_histories=(Pe, Pc) if keep_chambers else None)


def force_velocity_characteristic(designs, *, amplitude: float, velocity_amplitudes, solver: str = "dynamic",
                                  cycles: int = 1, samples_per_cycle: int = 2000) -> pd.DataFrame:
    """Peak forces against peak velocity over a sweep of sinusoids (the paper's Fig. 9), tidy.

    One row per (design, velocity amplitude): peak extension force, peak compression force and
    the energy per cycle, each over the last cycle.

    Parameters
    ----------
    designs : DamperDesigns or LinearDampers
        The batch to sweep [SI].
    amplitude : float
        Displacement amplitude of every sinusoid [m].
    velocity_amplitudes : array_like
        Peak velocities of the sweep [m/s]; the frequency of each is ``v / (2 pi amplitude)``.
    solver : {"dynamic", "dynamic_single_pressure", "quasi_static"}
        Model [-]: two chambers with check valves, compressible oil, implicit BDF2 ("dynamic"); the
        paper's one-pressure form, compressible oil ("dynamic_single_pressure"); or no storage term.
    cycles : int
        Cycles of each sinusoid [-]; the metrics are read on the last.
    samples_per_cycle : int
        Samples per cycle [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``design``, ``velocity_amplitude_m_s`` [m/s], ``frequency_Hz`` [Hz], one column per
        metric named with its unit (peak forces [N], energy per cycle [J]) and ``converged``.

    Notes
    -----
    The paper's Fig. 9 (force-velocity characteristic).
    """
    from workbench.damper import metrics
    from workbench.excitation import velocity_sweep

    rows = []
    for ex in velocity_sweep(amplitude=amplitude, velocity_amplitudes=velocity_amplitudes, cycles=cycles,
                             samples_per_cycle=samples_per_cycle):
        res = simulate(designs, ex, solver)
        vals = metrics.evaluate(res, ["peak_extension_force", "peak_compression_force", "energy_per_cycle"])
        rows.append(pd.DataFrame({"design": np.arange(res.n), "velocity_amplitude_m_s": ex.velocity_amplitude,
                                  "frequency_Hz": ex.frequency,
                                  **{f"{k}_{metrics.metric(k).unit}": v for k, v in vals.items()},
                                  "converged": res.converged}))
    return pd.concat(rows, ignore_index=True)


def map_chunks(designs: DamperDesigns, excitation: Excitation, reduce: Callable[[SimulationResult], dict],
               solver: str = "dynamic", *, chunk_size: int = 2048, progress: Callable[[int], None] | None = None,
               friction_velocity: float = DEFAULT_FRICTION_VELOCITY, keep_chambers: bool = True,
               last_cycle_only: bool = False) -> dict[str, np.ndarray]:
    """Simulate chunk by chunk and keep only ``reduce(result) -> {name: (chunk,) array}``.

    Memory stays bounded by the chunk, whatever the batch size; the output does not depend on
    ``chunk_size``. ``progress(k)`` is called with the number of designs finished in each chunk.
    ``keep_chambers=False, last_cycle_only=True`` is the metrics-only path (see :func:`simulate`):
    no chamber histories, only the last cycle stored.

    Parameters
    ----------
    designs : DamperDesigns
        The batch [SI].
    excitation : Excitation
        Displacement [m] and velocity [m/s] at the sample times [s].
    reduce : callable
        ``SimulationResult -> {name: (chunk,) array}`` [units of its own outputs].
    solver : {"dynamic", "dynamic_single_pressure", "quasi_static"}
        Model [-]: two chambers with check valves, compressible oil, implicit BDF2 ("dynamic"); the
        paper's one-pressure form, compressible oil ("dynamic_single_pressure"); or no storage term.
    chunk_size : int
        Designs per compiled-kernel call [-] (bounds the temporary memory).
    friction_velocity : float
        Regularisation velocity of the friction sign in dynamic runs [m/s].
    keep_chambers : bool
        Two chambers only [-]: store each chamber's pressure history (needed by ``flows`` and the
        per-chamber metrics); False keeps the higher one as ``pressure``.
    last_cycle_only : bool
        Store the histories of the excitation's last cycle only [-] (what the metric catalogue reads);
        the result's ``excitation`` is then that last cycle. For metrics-only runs (sensitivity,
        search) of multi-cycle excitations.
    progress : callable, optional
        Called with the number of designs finished in each chunk [-].

    Returns
    -------
    dict of str to numpy.ndarray, shape (designs,)
        The outputs of ``reduce``, concatenated over the chunks, in their own units.

    Notes
    -----
    Orchestration only: the physics is :func:`simulate`'s.
    """
    out: dict[str, list] = {}
    for lo in range(0, len(designs), chunk_size):
        res = simulate(designs[lo:lo + chunk_size], excitation, solver, chunk_size=chunk_size,
                       friction_velocity=friction_velocity, keep_chambers=keep_chambers,
                       last_cycle_only=last_cycle_only)
        for k, val in reduce(res).items():
            out.setdefault(k, []).append(np.asarray(val))
        if progress is not None:
            progress(res.n)
    return {k: np.concatenate(v) for k, v in out.items()}
