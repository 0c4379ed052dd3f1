"""The damper model for a batch of designs: constants, flows and forces from the equations.

Assembles eqs. (1)-(18) (modules ``oil``, ``geometry``, ``leakage``, ``orifices``, ``valve``) for
:class:`~workbench.damper.design.DamperDesigns`. The solvers (``solvers.py``) only integrate the
pressure; everything else (forces, the flow through each path) is computed here from it, so the
two never disagree.
"""

from __future__ import annotations

import numpy as np

from workbench.damper import geometry, leakage, oil, orifices, valve
from workbench.damper.designs import VALVE_LIFT_TABLE, DamperDesigns
from workbench.errors import InputError

# columns of the per-design constant table handed to the compiled kernel
CONSTANTS = ("A_ann", "A_rod", "A_bore", "travel", "K0", "valve_coef", "lift_gain", "max_lift",
             "leak_ext", "leak_cmp", "P0", "eps0", "beta_e0", "mu0", "rho0", "alpha_p", "lambda_T",
             "alpha_T", "T", "T0",
             # two-chamber model (appended: the single-pressure kernel's columns keep their places)
             "leak_seal", "leak_annulus", "leak_bore", "check_crack", "check_gain", "foot_crack", "foot_gain",
             "relief_pressure", "relief_gain", "p_floor", "p_transition", "f_c", "rho_T", "mu_T",
             "two_over_rho_T", "inv_mu_T", "inv_beta_e0", "inv_P0")
# the compression valve's lift table (valve.table_lift): knot pressures, then slope increments
CONSTANTS = CONSTANTS + tuple(f"lift_p{k}" for k in range(valve.LIFT_KNOTS)) \
    + tuple(f"lift_s{k}" for k in range(valve.LIFT_KNOTS))
IDX = {name: i for i, name in enumerate(CONSTANTS)}
#: First columns of the lift table's knot pressures [Pa] and slope increments [m/Pa].
LIFT_P, LIFT_S = IDX["lift_p0"], IDX["lift_s0"]
#: Name under which a batch carries as-built stack lift tables (``ds.params``, shape (n, K, 2)).


def lift_knots(ds: DamperDesigns) -> tuple[np.ndarray, np.ndarray]:
    """Knot pressures and slope increments of each design's lift against the chamber pressure.

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]; optionally ``ds.params["valve_lift_table"]`` (n, <= LIFT_KNOTS, 2)
        [Pa, m/Pa].

    Returns
    -------
    (ndarray, ndarray), shape (n, LIFT_KNOTS) each
        Knot pressures [Pa] (unused: inf) and slope increments [m/Pa] (unused: 0).

    Notes
    -----

    A design without an as-built table (no ``valve_lift_table`` in ``ds.params``, or a NaN row) has
    eq. (17): one knot at 0 with slope ``Ce Cw / (E sum h^3)``, unchanged from the paper's model. A
    table row ``(n_knots, 2)`` holds the stack's knots against the valve pressure on the face shim
    (:func:`workbench.shim.contact.lift_table`: ``pressure``, ``slope``; padded with ``inf``, 0); the
    face pressure is ``Ce P`` (eq. 17's equivalent uniform pressure), so the chamber-pressure knots
    are ``p_k / Ce`` and the slopes ``Ce s_k``.
    """
    p = ds.params
    n, K = len(ds), valve.LIFT_KNOTS
    kp = np.full((n, K), np.inf)
    ks = np.zeros((n, K))
    kp[:, 0] = 0.0
    ks[:, 0] = p["Ce"] * p["Cw"] / (p["E"] * ds.sum_h3)                      # eq. (17)
    table = p.get(VALVE_LIFT_TABLE)
    if table is not None:
        table = np.asarray(table, dtype=float)
        if table.ndim != 3 or table.shape[0] != n or table.shape[1] > K or table.shape[2] != 2:
            raise InputError(f"`{VALVE_LIFT_TABLE}` must have shape (designs, <= {K} knots, 2), got {table.shape}")
        has = np.isfinite(table[:, 0, 0])
        ce = p["Ce"][has, None]
        kp[has, :table.shape[1]] = table[has, :, 0] / ce
        ks[has, :table.shape[1]] = np.where(np.isfinite(table[has, :, 0]), table[has, :, 1] * ce, 0.0)
    return kp, ks


def design_constants(ds: DamperDesigns) -> np.ndarray:
    """Per-design constants ``(n, len(CONSTANTS))`` used by the kernel (SI units).

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.

    Returns
    -------
    numpy.ndarray, shape (n, len(CONSTANTS))
        Column ``IDX[name]`` holds constant ``name`` in SI units: areas [m^2], lengths [m],
        conductances [m^3], pressures [Pa] (``p_floor``, ``check_crack``, ... gauge; ``P0`` absolute),
        gains [m^3/(s Pa)], densities [kg/m^3], viscosities [Pa s], temperatures [degC].

    Notes
    -----
    Assembles eqs. (1)-(4), (10), (12), (14), (17)-(18) of the paper per design.
    """
    p = ds.params
    cols = {
        "A_ann": geometry.annulus_area(p["D"], p["d"]),
        "A_rod": geometry.rod_area(p["d"]),
        "A_bore": geometry.bore_area(p["D"]),
        "travel": p["H"] - p["H_p"],
        "K0": p["Cd1"] * orifices.circle_area(p["d0"]),
        "valve_coef": p["Cd2"] * 2.0 * np.pi * p["r_s"],                # eq. (18)
        "lift_gain": p["Ce"] * p["Cw"] / (p["E"] * ds.sum_h3),            # eq. (17)
        "max_lift": p["valve_max_lift"],
        "leak_ext": leakage.extension_leak_conductance(p["D"], p["d"], p["delta1"], p["L"], p["delta2"],
                                                       p["l_r"], p["delta3"], p["R1"], p["R2"]),
        "leak_cmp": leakage.compression_leak_conductance(p["d"], p["delta2"], p["l_r"], p["delta3"],
                                                         p["R1"], p["R2"]),
    }
    for name in ("P0", "eps0", "beta_e0", "mu0", "rho0", "alpha_p", "lambda_T", "alpha_T", "T", "T0"):
        cols[name] = p[name]
    seal, guide, port = leakage.leak_path_conductances(p["D"], p["d"], p["delta1"], p["L"], p["delta2"], p["l_r"],
                                                       p["delta3"], p["R1"], p["R2"])
    cols.update(leak_seal=seal, leak_annulus=guide + port, leak_bore=port,
                p_floor=p["vapour_pressure"] - p["P0"],  # gauge value of the absolute cavitation floor
                # temperature factors of eqs. (5)-(6), once per design rather than per Newton iteration
                rho_T=p["rho0"] * np.exp(-p["alpha_T"] * (p["T"] - p["T0"])),
                mu_T=p["mu0"] * np.exp(-p["lambda_T"] * (p["T"] - p["T0"])))
    cols.update(two_over_rho_T=2.0 / cols["rho_T"], inv_mu_T=1.0 / cols["mu_T"], inv_beta_e0=1.0 / p["beta_e0"],
                inv_P0=1.0 / p["P0"])
    for name in ("check_crack", "check_gain", "foot_crack", "foot_gain", "relief_pressure", "relief_gain",
                 "p_transition", "f_c"):
        cols[name] = p[name]
    kp, ks = lift_knots(ds)
    for k in range(valve.LIFT_KNOTS):
        cols[f"lift_p{k}"], cols[f"lift_s{k}"] = kp[:, k], ks[:, k]
    return np.ascontiguousarray(np.stack([np.asarray(cols[c], dtype=float) for c in CONSTANTS], axis=1))


def inlet_area(ds: DamperDesigns, x) -> np.ndarray:
    """Open inlet area [m^2], shape (designs, samples), from the guide-seat shielding law.

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    x : array_like, shape (samples,) or (designs, samples)
        Piston displacement from mid-stroke, positive in extension [m].

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        Open inlet area [m^2].

    Notes
    -----
    Eq. (12) of the paper (step law) or the design note's partial-coverage law.
    """
    return orifices.inlet_open_area(x, ds.inlet_positions, ds.inlet_diameters, ds.shielding)


def extension_orifice_coefficient(ds: DamperDesigns, x) -> np.ndarray:
    """``Cd1 A_eff(x)`` [m^2] of the extension paths, shape (designs, samples), eqs. (12)-(13).

    ``x`` has shape (samples,): one excitation shared by the batch.

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    x : array_like, shape (samples,)
        Piston displacement from mid-stroke, positive in extension, shared by the batch [m].

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        ``Cd1 A_eff`` [m^2]; the extension flow is this times ``sqrt(2 P / rho)``.

    Notes
    -----
    Eqs. (12)-(13) of the paper.
    """
    return orifices.extension_coefficients(x, ds.inlet_positions, ds.inlet_diameters, ds.outlet_area,
                                           orifices.circle_area(ds.params["d0"]), ds.params["Cd1"],
                                           ds.shielding, ds.flow_network)


def oil_state(ds: DamperDesigns, P):
    """Density and viscosity at gauge pressure ``P`` (designs, samples) [Pa] (eqs. 5-7).

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    P : array_like, shape (designs, samples)
        Chamber pressure, gauge (above the reservoir's P0) [Pa].

    Returns
    -------
    rho, mu : tuple of numpy.ndarray, shape (designs, samples)
        Density [kg/m^3] and dynamic viscosity [Pa s] at the absolute pressure ``P + P0``.

    Notes
    -----
    Eqs. (5)-(7) of the paper.
    """
    p = {k: ds.params[k][:, None] for k in ("P0", "eps0", "beta_e0", "mu0", "rho0", "alpha_p",
                                            "lambda_T", "alpha_T", "T", "T0")}
    p_abs = P + p["P0"]
    rho = oil.density(p_abs, p["T"], p["rho0"], p["eps0"], p["P0"], p["beta_e0"], p["alpha_T"], p["T0"])
    mu = oil.viscosity(p_abs, p["T"], p["mu0"], p["eps0"], p["P0"], p["alpha_p"], p["lambda_T"], p["T0"])
    return rho, mu


def flows(ds: DamperDesigns, x, v, P) -> dict[str, np.ndarray]:
    """Flow through each path [m^3/s], shape (designs, samples), at pressure ``P`` [Pa gauge].

    Keys: ``displaced`` (A|v|, eqs. 3-4), ``d0`` (constant orifice), ``rod`` (inlets/outlets,
    extension only), ``valve`` (shim stack, compression only), ``leak`` (eq. 10) and
    ``storage`` (the remainder, stored by compressibility, eq. 8).

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    x : array_like, shape (samples,) or (designs, samples)
        Piston displacement from mid-stroke, positive in extension [m].
    v : array_like, shape (samples,) or (designs, samples)
        Piston velocity, positive in extension [m/s].
    P : array_like, shape (designs, samples)
        Chamber pressure, gauge (above the reservoir's P0) [Pa].

    Returns
    -------
    dict of str to numpy.ndarray, shape (designs, samples)
        Volume flow of each path [m^3/s], keys as above.

    Notes
    -----
    Eqs. (3)-(4), (8), (10), (12)-(14) and (17)-(18) of the paper.
    """
    n = len(ds)
    x = np.broadcast_to(np.asarray(x, float), (n, np.shape(x)[-1]))
    v = np.broadcast_to(np.asarray(v, float), x.shape)
    ext = v >= 0.0
    c = design_constants(ds)
    rho, mu = oil_state(ds, P)
    root = np.sqrt(2.0 * np.maximum(P, 0.0) / rho)
    a_in = inlet_area(ds, x)
    a0 = orifices.circle_area(ds.params["d0"])[:, None]
    a_out = ds.outlet_area[:, None]
    literal = ds.flow_network == "literal"
    a_eff = orifices.extension_effective_area(a_in, a_out, a0, literal)
    share_d0, share_rod = orifices.path_split(a_in, a_out, a0, literal)
    cd1 = ds.params["Cd1"][:, None]
    q_ext = cd1 * a_eff * root
    kp, ks = lift_knots(ds)
    lift = valve.tabulated_lift(P, kp, ks, ds.params["valve_max_lift"][:, None])   # eq. (17) or the stack's table
    q_valve = valve.valve_flow(P, rho, ds.params["Cd2"][:, None], ds.params["r_s"][:, None], lift)
    q_d0_cmp = cd1 * a0 * root
    leak_c = np.where(ext, c[:, IDX["leak_ext"], None], c[:, IDX["leak_cmp"], None])
    area = np.where(ext, c[:, IDX["A_ann"], None], c[:, IDX["A_rod"], None])
    out = {
        "displaced": area * np.abs(v),
        "d0": np.where(ext, q_ext * share_d0, q_d0_cmp),
        "rod": np.where(ext, q_ext * share_rod, 0.0),
        "valve": np.where(ext, 0.0, q_valve),
        "leak": leak_c * P / mu,
    }
    out["storage"] = out["displaced"] - out["d0"] - out["rod"] - out["valve"] - out["leak"]
    return out


def pressurised_volume(ds: DamperDesigns, x, v) -> np.ndarray:
    """Volume under pressure [m^3]: V_ext in extension, V_ext + V_cmp in compression (design note).

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    x : array_like, shape (samples,) or (designs, samples)
        Piston displacement from mid-stroke, positive in extension [m].
    v : array_like, shape (samples,) or (designs, samples)
        Piston velocity, positive in extension [m/s].

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        Pressurised oil volume [m^3].

    Notes
    -----
    Eq. (9) of the paper, read as in the design note (:func:`~workbench.damper.geometry.chamber_volumes`).
    """
    p = ds.params
    x = np.asarray(x, float)
    v_ext, v_cmp = geometry.chamber_volumes(x, p["D"][:, None], p["d"][:, None], p["H"][:, None], p["H_p"][:, None])
    return np.where(np.asarray(v) >= 0.0, v_ext, v_ext + v_cmp)


def force(ds: DamperDesigns, v, P, friction_velocity: float | None = None) -> np.ndarray:
    """Damper force [N], positive in tension, eqs. (1)-(2).

    Extension: ``A_ann P + f_c``; compression: ``-(A_rod P + f_c)``. The friction sign is
    ``tanh(v / friction_velocity)`` when a regularisation velocity is given (dynamic runs,
    coupled dynamics), else ``sign(v)``.

    Parameters
    ----------
    ds : DamperDesigns
        Batch of n designs [SI]: every parameter in the SI unit of :func:`~workbench.damper.design.parameter_table`.
    v : array_like, shape (samples,) or (designs, samples)
        Piston velocity, positive in extension [m/s].
    P : array_like, shape (designs, samples)
        Chamber pressure, gauge (above the reservoir's P0) [Pa].
    friction_velocity : float, optional
        Regularisation velocity of the friction sign [m/s]; None (or 0) for ``sign(v)``.

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        Damper force, positive in tension [N].

    Notes
    -----
    Eqs. (1)-(2) of the paper.
    """
    p = ds.params
    v = np.asarray(v, float)
    ext = v >= 0.0
    a_ann = geometry.annulus_area(p["D"], p["d"])[:, None]
    a_rod = geometry.rod_area(p["d"])[:, None]
    s = np.tanh(v / friction_velocity) if friction_velocity else np.sign(v)
    signed_area = np.where(ext, a_ann, -a_rod)  # (designs, samples) without a second product
    return signed_area * P + p["f_c"][:, None] * s
