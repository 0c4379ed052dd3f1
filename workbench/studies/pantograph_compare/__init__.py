"""Study kind ``pantograph_compare``: the paper's Figs. 10-12 for our pantograph, linear vs nonlinear.

Runs the study's pantograph installation (:mod:`workbench.pantograph`, with its pneumatic drive) with the
study's linear damper (extension only by default) and the J6H36-02-00 nonlinear damper: raising
(head height, contact force, bellows pressure), operation against the catenary at every speed
(contact-force figures, the damper's working point against its first inlet hole) and lowering
through the valve plate's throttle and the automatic dropping device's quick exhaust (head
velocity and acceleration); tables of the figures, a sensitivity of the verdicts to the
installation, and a report stating, for each of the paper's three claims, whether the model
reproduces it and by how much. The pantograph's parameters are chosen from physics and published
data beforehand (its installation file); nothing here tunes them.

Study file::

    kind: pantograph_compare
    dampers:   {linear_C_N_s_per_m: 172000, linear_bidirectional: false,
                nonlinear: {base: J6H36-02-00, overrides: {}}}
    installation: null            # the pantograph's installation file, relative to this file
                                  # (null: workbench/pantograph/parameters/dsa_representative.yaml)
    pantograph: {overrides: {}}   # installation values by name, file units: "1.3 m", 76 (deg), "1.33 rad"
    raising:   {t_end_s: 14, dt_s: 1e-3, settle_band: 0.1, impact_window_s: 0.5}
    lowering:  {t_end_s: 6, dt_s: 1e-3, clearance_m: 0.2, clear_time_requirement_s: 3,
                exhausts: [lowering_throttle, quick_exhaust]}   # the first decides claim 3
    operation: {speed_km_h: 300, speeds_km_h: [250, 300, 350], dt_s: 1e-3, n_spans: 12,
                skip_spans: 4, band: 0.3, lowpass_Hz: 20,
                catenary: {model: finite_element, parameter_set: en50318, element_size_m: 0.25},
                cross_check: {model: stiffness}}                # decides nothing: a quick option
    sensitivity: {enabled: true, working_heights_m: [...], crank_radius_scales: [...],
                  raising_throttle_scales: [...], lowering_throttle_scales: [...],
                  contact_dampings_N_s_per_m: [...]}
    claim_thresholds: {softer_impact_ratio: 0.9, raising_time_ratio: 1.1, contact_std_ratio: 0.95,
                       in_band_gain_points: 1, actual_max_ratio: 0.95, half_low: 0.4, half_high: 0.6}
"""

from workbench.studies.pantograph_compare import report
from workbench.studies.pantograph_compare.run import execute
from workbench.studies.pantograph_compare.schema import Config, check

__all__ = ["Config", "check", "execute", "run"]


def run(config: Config, ctx):
    """Run the study and write its report (the registry's entry point); returns the Result."""
    result = execute(config, ctx)
    report.write(result, ctx)
    return result
