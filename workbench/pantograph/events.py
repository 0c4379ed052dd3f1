"""The figures of a raising or lowering run, updated step by step for every design at once.

Raising: time to contact, contact speed, impact (the largest contact force within the impact window),
settle time, raising speed, overshoot, rebound. Lowering: release, clear of the wire, touchdown
time and velocity, peak deceleration and speed. Each is found by linear interpolation of the
step at which its level is crossed; the engines of :mod:`workbench.pantograph.raise_lower` share it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.pantograph.parameter_set import PantographParameters

TOUCHDOWN_HOLD = 0.5  # [s] after the last touchdown a metrics-only lowering run stops


class RunEvents:
    """Per-design event figures of a run, updated step by step with masks (no loop over designs)."""

    def __init__(self, mode, n, p: PantographParameters, band, window, clearance, command_time, Fc0):
        self.raising = mode == "raising"
        self.F_s, self.band, self.window, self.clear = p.static_contact_force, band, window, clearance
        self.z_wire, self.cmd = p.working_height, command_time
        self.z_lo, self.z_hi = (f * p.working_height for f in (p.raising_speed_span_low, p.raising_speed_span_high))
        self.hold = p.settle_hold_time
        nan = np.full(n, np.nan)
        self.t_contact, self.v_contact, self.t_last_out = nan.copy(), nan.copy(), nan.copy()
        self.t_lo, self.t_hi = nan.copy(), nan.copy()
        self.impact, self.peak_force, self.rebound = np.zeros(n), np.zeros(n), np.zeros(n)
        self.t_release, self.t_clear, self.t_housed, self.v_touch = nan.copy(), nan.copy(), nan.copy(), nan.copy()
        self.peak_brake, self.peak_touch, self.peak_speed = np.zeros(n), np.zeros(n), np.zeros(n)
        self.ever_contact = np.zeros(n, dtype=bool)
        self.housed = np.zeros(n, dtype=bool)
        self.Fc_prev = Fc0

    @staticmethod
    def _crossing(t0, dt, a0, a1, level):
        """Time of the crossing of ``level`` between ``a0`` (at t0) and ``a1`` (at t0 + dt), linear."""
        d = a1 - a0
        return t0 + dt * np.clip((level - a0) / np.where(d != 0, d, 1.0), 0.0, 1.0)

    def update(self, t0, dt, z0, z1, w0, w1, vz0, vz1, az, az_prev, Fc_end):
        t1, rel0 = t0 + dt, t0 - self.cmd
        after = t1 > self.cmd
        gap0, gap1 = self.z_wire + w0 - z0, self.z_wire + w1 - z1  # > 0 off the wire
        if self.raising:
            for level, attr in ((self.z_lo, "t_lo"), (self.z_hi, "t_hi")):
                up = after & np.isnan(getattr(self, attr)) & (z1 >= level)
                if up.any():
                    setattr(self, attr, np.where(up, self._crossing(rel0, dt, z0, z1, level), getattr(self, attr)))
            hit = after & ~self.ever_contact & (Fc_end > 0.0)
            if hit.any():
                tc = self._crossing(rel0, dt, gap0, gap1, 0.0)
                self.t_contact = np.where(hit, tc, self.t_contact)
                self.v_contact = np.where(hit, vz0 + (tc - rel0) / dt * (vz1 - vz0), self.v_contact)
                self.ever_contact |= hit
            in_window = self.ever_contact & (t1 - self.cmd <= self.t_contact + self.window)
            self.impact = np.where(in_window, np.maximum(self.impact, Fc_end), self.impact)
            self.peak_force = np.where(self.ever_contact, np.maximum(self.peak_force, Fc_end), self.peak_force)
            self.rebound = np.where(self.ever_contact & (Fc_end <= 0.0), self.rebound + dt, self.rebound)
            out = self.ever_contact & (np.abs(Fc_end - self.F_s) > self.band * self.F_s)
            self.t_last_out = np.where(out, t1 - self.cmd, self.t_last_out)
            return
        released = after & np.isnan(self.t_release) & (Fc_end <= 0.0)
        if released.any():
            self.t_release = np.where(released, self._crossing(rel0, dt, self.Fc_prev, Fc_end, 0.0), self.t_release)
        self.Fc_prev = Fc_end
        cleared = after & np.isnan(self.t_clear) & (gap1 >= self.clear)
        if cleared.any():
            self.t_clear = np.where(cleared, self._crossing(rel0, dt, gap0, gap1, self.clear), self.t_clear)
        touch = after & ~self.housed & (z1 <= 0.0)
        if touch.any():
            th = self._crossing(rel0, dt, z0, z1, 0.0)
            self.t_housed = np.where(touch, th, self.t_housed)
            # the speed at the crossing, from the step's start and the acceleration before the
            # buffer acted (the touchdown step's own acceleration already includes the buffer)
            self.v_touch = np.where(touch, -(vz0 + (th - rel0) * az_prev), self.v_touch)
            self.housed |= touch
        self.peak_brake = np.where(after & ~self.housed, np.maximum(self.peak_brake, az), self.peak_brake)
        self.peak_touch = np.where(self.housed, np.maximum(self.peak_touch, az), self.peak_touch)
        self.peak_speed = np.maximum(self.peak_speed, -vz1)

    def done(self, t1) -> bool:
        """Every design's figures are final (metrics-only runs stop here)."""
        if self.raising:
            return bool(np.all(self.ever_contact
                               & (t1 - self.cmd - np.nan_to_num(self.t_last_out, nan=0.0) >= self.hold)))
        return bool(np.all(self.housed & (t1 - self.cmd - self.t_housed >= TOUCHDOWN_HOLD)))

    def metrics(self, t_end, final_force) -> pd.DataFrame:
        if self.raising:
            hold = (t_end - self.cmd) - self.t_last_out >= self.hold
            settle = np.where(self.ever_contact & hold, self.t_last_out, np.nan)
            settle = np.where(self.ever_contact & np.isnan(self.t_last_out), self.t_contact, settle)  # never out
            peak = np.where(self.ever_contact, self.peak_force, np.nan)
            return pd.DataFrame({
                "time_to_contact_s": self.t_contact, "impact_force_N": np.where(self.ever_contact, self.impact, np.nan),
                "settle_time_s": settle, "final_contact_force_N": final_force,
                "contact_speed_m_s": self.v_contact,
                "raising_speed_m_s": (self.z_hi - self.z_lo) / (self.t_hi - self.t_lo),
                "peak_contact_force_N": peak, "overshoot_percent": 100.0 * (peak / self.F_s - 1.0),
                "rebound_time_s": np.where(self.ever_contact, self.rebound, np.nan),
            })
        return pd.DataFrame({
            "lowering_time_s": self.t_housed, "clear_time_s": self.t_clear, "touchdown_velocity_m_s": self.v_touch,
            "peak_deceleration_m_s2": np.where(np.isnan(self.t_housed) & (self.peak_brake == 0), np.nan,
                                               self.peak_brake),
            "touchdown_deceleration_m_s2": np.where(self.housed, self.peak_touch, np.nan),
            "peak_speed_m_s": self.peak_speed, "release_time_s": self.t_release,
            "touchdown_to_peak_speed": self.v_touch / np.where(self.peak_speed > 0, self.peak_speed, np.nan),
        })
