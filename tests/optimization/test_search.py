"""The search: finds a hidden design from a band around its loop; resumes; workers join; the
convex seed; constraints reach optuna through Trial.set_constraint."""


import numpy as np
import pytest

from workbench.damper import metrics, reference_design, simulate
from workbench.excitation import sinusoid
from workbench.optimization import Constraints, DesignSpace, Evaluator, Objective, TargetEnvelope, Values, Variable
from workbench.optimization.convex_seed import convex_seed
from workbench.optimization.search import BatchSearch, Outcome, create_sampler

EXC = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.1, samples_per_cycle=250)
HIDDEN = {"d0": 0.65e-3, "inlet_count": 5.0, "inlet_first": 6.0e-3, "inlet_gap": 2.0e-3, "inlet_diameter": 1.2e-3}


def small_space():
    return DesignSpace(reference_design(), [
        Variable("d0", Values(low=0.40e-3, high=1.00e-3, step=0.05e-3)),
        Variable("inlet_count", Values(low=3, high=7, integer=True)),
        Variable("inlet_first", Values(low=0.0, high=12e-3, step=0.2e-3)),
        Variable("inlet_gap", Values(low=1.0e-3, high=4.0e-3, step=0.2e-3)),
        Variable("inlet_diameter", Values(low=0.8e-3, high=1.6e-3, step=0.05e-3)),
    ])


def band_around(design, rel=0.15, floor=150.0):
    """Envelope = the design's extension loop +-15 % (at least +-150 N), x in -20..22 mm."""
    res = simulate(design, EXC, "dynamic")
    m = EXC.v > 1e-9
    x, f = EXC.x[m], res.force[0, m]
    keep = (x >= -20e-3) & (x <= 22e-3)  # the loop's own samples: the band follows its steep rise
    grid, F = x[keep], f[keep]
    half = np.maximum(rel * np.abs(F), floor)
    return metrics.Envelope(grid, F - half, F + half)


def problem(space, env):
    return Evaluator(space, [Objective("envelope_violation")], Constraints(ligament_min=0.5e-3, ligament_rows=2),
                     excitations={"v010": EXC}, envelopes=[TargetEnvelope("band", "v010", env)])


def outcome_of(evaluator):
    def evaluate(points):
        r = evaluator.evaluate(points)
        return Outcome(r.objectives, r.constraints, r.constraint_names, r.details.to_dict(orient="records"))
    return evaluate


def test_search_finds_a_design_inside_the_band_of_a_hidden_design(tmp_path):
    space = small_space()
    env = band_around(space.design(HIDDEN))
    ev = problem(space, env)
    assert ev.evaluate([HIDDEN]).objectives[0, 0] == 0.0  # the hidden design is inside its own band
    ref_violation = ev.evaluate_designs(reference_design(), 1).objectives[0, 0]
    assert ref_violation > 100.0  # and the baseline is not
    search = BatchSearch(storage=tmp_path / "s.journal", study_name="hidden", directions=["minimize"],
                         metric_names=ev.objective_names, sampler=create_sampler("tpe", seed=7, n_objectives=1),
                         suggest=space.suggest, evaluate=outcome_of(ev))
    best = np.inf
    while best > 0.0 and search.stats.trials < 600:
        search.run(50, 25)
        feasible = [t for t in search.persistent.trials
                    if t.values is not None and all(c <= 0 for c in t.constraints.values())]
        best = min(t.values[0] for t in feasible)
    assert best == 0.0, f"best violation {best:.1f} N after {search.stats.trials} trials"
    # constraints went through optuna 5's Trial.set_constraint
    assert set(search.persistent.trials[0].constraints) == {"ligament", "stroke"}
    assert search.stats.trials <= 600  # found within the bounded budget


def test_stopped_search_resumes_and_a_second_worker_joins(tmp_path):
    space = small_space()
    ev = problem(space, band_around(space.design(HIDDEN)))
    path = tmp_path / "r.journal"

    def open_search(seed):
        return BatchSearch(storage=path, study_name="resume", directions=["minimize"], metric_names=ev.objective_names,
                           sampler=create_sampler("tpe", seed=seed, n_objectives=1), suggest=space.suggest,
                           evaluate=outcome_of(ev))

    a = open_search(1)
    a.run(30, 10)
    assert a.completed() == 30
    b = open_search(2)           # a new process: sees the 30 trials, adds its own
    assert len(b.mirror.trials) == 30
    b.run(20, 10)
    a.run(10, 10)                # the first worker picks up the second one's trials before its batch
    assert a.completed() == 60 and len(a.mirror.trials) == 60
    assert not [t for t in a.persistent.trials if t.state.name == "RUNNING"]
    uids = [t.user_attrs["uid"] for t in a.persistent.trials]
    assert len(set(uids)) == 60


def test_convex_seed_is_a_valid_manufacturable_start(monkeypatch):
    space = DesignSpace(reference_design(), [
        Variable("d0", Values(low=0.40e-3, high=1.00e-3, step=0.05e-3)),
        Variable("inlet_count", Values(low=3, high=8, integer=True)),
        Variable("inlet_first", Values(low=-2e-3, high=14e-3, step=1e-4)),
        Variable("inlet_gap", Values(low=0.5e-3, high=5e-3, step=1e-4), each=True),
        Variable("inlet_diameter", Values(low=0.5e-3, high=1.6e-3, step=0.05e-3), each=True),
    ])
    hidden = dict({k: v.lowest for k, v in space.parameters().items()}, d0=0.7e-3, inlet_count=6.0, inlet_first=5e-3)
    hidden.update({f"inlet_gap_{k}": 1.5e-3 for k in range(1, 8)})
    hidden.update({f"inlet_diameter_{k}": 1.0e-3 for k in range(8)})
    env = band_around(space.design(hidden), rel=0.25, floor=300.0)
    import cvxpy as cp

    solves = []
    solve = cp.Problem.solve

    def recorded(self, *args, **kwargs):
        solves.append(kwargs)
        return solve(self, *args, **kwargs)

    monkeypatch.setattr(cp.Problem, "solve", recorded)
    seed = convex_seed(space, env, EXC, ligament=0.5e-3, rows=2)
    assert seed.fit.solver == "CLARABEL" and seed.fit.status == "optimal"
    # Clarabel on one thread: its default pool's idle threads spin for the rest of the run
    assert solves and all(kw.get("max_threads") == 1 for kw in solves)
    point = seed.point
    assert space.round(point) == point                      # already on the drill grid
    pos, dia = space.holes(point)
    from workbench.optimization import ligament_widths

    assert ligament_widths(pos[None], dia[None], rows=2)[0] >= 0.5e-3 - 1e-9
    ev = problem(space, env)
    seeded = ev.evaluate([point]).objectives[0, 0]
    baseline = ev.evaluate_designs(reference_design(), 1).objectives[0, 0]
    assert seeded < baseline  # a start better than the baseline design


def test_the_hole_fit_equals_the_dense_step_law_problem():
    """fit_inlet_areas writes the step law (open area = sum of the holes beyond x, eq. 12) as a
    sparse recursion; the same problem with the dense 0/1 matrix, written here in cvxpy, has the
    same solution (within the solvers' tolerance)."""
    import cvxpy as cp

    from workbench.optimization.convex_seed import fit_inlet_areas, inlet_schedule

    space = small_space()
    env = band_around(space.design(HIDDEN))
    s = np.pi / 4 * 0.8e-3**2
    cand = np.arange(-1e-3, 20e-3, 2e-4)
    for d0 in (0.5e-3, 0.8e-3):
        sched = inlet_schedule(space.base, env, EXC, d0, max_inlet_area=7 * np.pi / 4 * 1.6e-3**2)
        fit = fit_inlet_areas(sched, cand, area_scale=s)
        M = (sched.x[:, None] < cand[None, :]).astype(float)
        centre = np.minimum(np.where(np.isfinite(sched.inlet_area), sched.inlet_area / s, 1e6), 1e6)
        a_min = np.minimum(sched.inlet_area_min / s, 1e6)
        a_max = np.where(np.isfinite(sched.inlet_area_max), np.minimum(sched.inlet_area_max / s, 1e6), 1e6)
        w = 1.0 / (centre + np.pi / 4 * d0**2 / s)
        u = cp.Variable(len(cand), nonneg=True)
        wy = cp.multiply(w, M @ u)
        J = len(sched.x)
        obj = (cp.sum_squares(cp.pos(w * a_min - wy)) + cp.sum_squares(cp.pos(wy - w * a_max))
               + 0.1 * cp.sum_squares(wy - w * centre)) / J + 1e-3 * cp.sum(u)
        cp.Problem(cp.Minimize(obj)).solve(solver=cp.CLARABEL, max_threads=1)
        dense = np.maximum(u.value, 0.0) * s
        assert fit.status == "optimal" and fit.areas.sum() > 0
        assert np.abs(fit.areas - dense).max() <= 1e-6 * dense.max()


def test_robust_objective_is_the_worst_condition():
    space = small_space()
    env = band_around(space.design(HIDDEN))
    ev = Evaluator(space, [Objective("envelope_violation", robust="worst"),
                           Objective("peak_extension_force", excitation="v010", robust="mean")], Constraints(),
                   excitations={"v010": EXC}, envelopes=[TargetEnvelope("band", "v010", env)],
                   conditions=[{}, {"T": 10.0}, {"T": 80.0}])
    r = ev.evaluate([HIDDEN])
    per = [r.details[f"violation:band|c{j}"].iloc[0] for j in range(3)]
    assert r.objectives[0, 0] == pytest.approx(max(per))
    peaks = [r.details[f"peak_extension_force@v010|c{j}"].iloc[0] for j in range(3)]
    assert r.objectives[0, 1] == pytest.approx(np.mean(peaks))
    assert peaks[1] > peaks[0] > peaks[2]  # cold oil is denser: more force


def test_nsga2_crossover_is_the_one_asked_for_and_sbx_children_stay_near_their_parents():
    import optuna
    from optuna.samplers.nsgaii import SBXCrossover, UniformCrossover

    from workbench.optimization.search import create_sampler

    def operator(sampler):
        return sampler._child_generation_strategy._crossover

    assert isinstance(operator(create_sampler("nsga2", seed=1, n_objectives=2)), UniformCrossover)
    assert isinstance(operator(create_sampler("nsga2", seed=1, n_objectives=2, crossover="sbx")), SBXCrossover)
    # two parents at 0.30 and 0.32 on [0, 1]: SBX draws new values close to them (uniform only swaps)
    rng = np.random.RandomState(0)
    parents = np.array([[0.30], [0.32]])
    study = optuna.create_study(directions=["minimize", "minimize"])
    with pytest.warns(optuna.exceptions.ExperimentalWarning):
        sbx = SBXCrossover()
    kids = np.array([sbx.crossover(parents, rng, study, np.array([[0.0, 1.0]]))[0] for _ in range(400)])
    near = np.minimum(np.abs(kids - 0.30), np.abs(kids - 0.32))
    assert np.quantile(near, 0.9) < 0.02 and np.mean(near > 1e-9) > 0.3  # new values, close to a parent's
