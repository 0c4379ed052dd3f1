"""The explorer's page (a Bokeh document): the controls on the left, the plots and the sign-off
numbers on the right. A change of any control rebuilds the design (:mod:`.model`) and sends the
F-x loop first; the F-v peaks, pressures, lowering and the sign-off table follow on the next tick
(so the loop answers in tens of milliseconds while the rest is computed).

Widgets and data sources carry ``name`` s (``d0``, ``inlet_count``, ``inlet_position_0``, ...,
``loop_dynamic``, ``save``) so that a test, or a script, can find them in the browser.
"""

from __future__ import annotations

import dataclasses
import html
import re
from pathlib import Path

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import Button, ColumnDataSource, Div, LabelSet, Span, Spinner, TextInput
from bokeh.plotting import figure

from workbench.errors import InputError
from workbench.explorer import model

WIDTH = 800  # [px] the plots: with the 330 px controls the page fits 1,200 px
CONTROL = 105  # [px] a number box
UNBOUNDED_N = 1e11  # an envelope side beyond this [N] is unbounded (stored as +-1e12 N)
_MM_HINT = re.compile(r"; did you mean [^;]*\(lengths are in metres\)")


@dataclasses.dataclass
class Start:
    """What every page session shares: the start design, its drawing and figures, the envelopes."""

    design: object
    label: str
    drawing: model.Drawing
    loop: model.Loop
    details: model.Details
    envelopes: list
    save_as: Path


def prepare(design, label: str, envelopes=(), save_as: Path | None = None) -> Start:
    """Evaluate the start design once (also compiles the kernels before the page is served)."""
    drawing = model.drawing_of(design)
    lp = model.loop(design, drawing.excitation())
    return Start(design, label, drawing, lp, model.details(lp, list(envelopes)), list(envelopes),
                 save_as or Path("explorer_design.yaml"))


def _spinner(name, title, value, step, width=CONTROL, fmt="0[.]000", mode="float"):
    """A number box; its range (:data:`model.RANGES`) is checked by the page, not by the browser
    (which would clamp a typed value without a word)."""
    return Spinner(name=name, title=title, value=value, step=step, width=width, format=fmt, mode=mode)


def _range_key(name: str) -> str:
    """The :data:`model.RANGES` key of a control's name ("inlet_diameter_3" -> "inlet_diameter")."""
    for key in sorted(model.RANGES, key=len, reverse=True):
        if name == key or name.startswith(key + "_"):
            return key
    raise KeyError(name)


def _message(exc: Exception) -> str:
    """A plausibility message as the page shows it (its inputs are in mm: no unit-slip hint)."""
    return _MM_HINT.sub("", str(exc))


class Explorer:
    """One browser session's page."""

    def __init__(self, doc, start: Start):
        self.doc, self.start, self.version = doc, start, 0
        self.drawing, self.design = start.drawing, start.design
        self._controls()
        self._plots()
        self._show_loop(start.loop)
        self._show_details(start.loop, start.details)
        doc.add_root(row(self.controls, column(self.loop_fig, row(self.fv_fig, self.p_fig),
                                               row(self.low_fig, self.signoff), row(self.stack_fig, self.lift_fig))))
        doc.title = "workbench explorer"

    # --- controls --------------------------------------------------------------------------
    def _controls(self):
        d = self.drawing
        self.d0 = _spinner("d0", "d0 constant orifice [mm]", d.d0_mm, 0.01, width=2 * CONTROL)
        n = len(d.inlet_positions_mm)
        self.inlet_count = _spinner("inlet_count", "inlet holes", n, 1, mode="int")
        self.inlet_pos, self.inlet_dia = [], []
        for k in range(model.MAX_HOLES):
            pos = d.inlet_positions_mm[k] if k < n else d.inlet_positions_mm[-1] + 1.5 * (k - n + 1)
            dia = d.inlet_diameters_mm[k] if k < n else d.inlet_diameters_mm[-1]
            self.inlet_pos.append(_spinner(f"inlet_position_{k}", f"hole {k + 1} at x [mm]", pos, 0.1))
            self.inlet_dia.append(_spinner(f"inlet_diameter_{k}", f"hole {k + 1} ⌀ [mm]", dia, 0.05))
        self.outlets = []
        for sym, count, dia in d.outlets:
            self.outlets.append((sym, _spinner(f"outlet_count_{sym}", f"outlets {sym}: count", count, 1, mode="int"),
                                 _spinner(f"outlet_diameter_{sym}", f"{sym} ⌀ [mm]", dia, 0.05)))
        ns = len(d.shims_mm)
        self.shim_count = _spinner("shim_count", "shims", ns, 1, mode="int")
        self.shims = [_spinner(f"shim_{k}", f"h{k + 1} [mm]", d.shims_mm[k] if k < ns else d.shims_mm[-1], 0.05)
                      for k in range(model.MAX_SHIMS)]
        # a stack as built: each shim's diameter (its count is the stack's: the count box is fixed then)
        self.as_built = bool(d.shim_diameters_mm)
        self.shim_dia = [_spinner(f"shim_diameter_{k}", f"shim {k} ⌀ [mm]", d.shim_diameters_mm[k], 0.5)
                         for k in range(len(d.shim_diameters_mm))]
        self.shim_count.disabled = self.as_built
        self.T = _spinner("T", "oil temperature [°C]", d.T_degC, 5.0, fmt="0[.]0")
        self.air = _spinner("air", "entrained air [%]", d.air_percent, 0.05)
        self.amplitude = _spinner("amplitude", "amplitude [mm]", d.amplitude_mm, 1.0)
        self.velocity = _spinner("velocity", "velocity amplitude [m/s]", d.velocity_m_s, 0.01)
        self.message = Div(name="message", text="", width=320, styles={"color": "#b00"})
        self.save_path = TextInput(name="save_path", title="save the drawing as", value=str(self.start.save_as),
                                   width=320)
        self.save = Button(name="save", label="save design file", button_type="primary", width=160)
        self.save_status = Div(name="save_status", text="", width=320)
        numbers = [self.d0, self.inlet_count, self.shim_count, self.T, self.air, self.amplitude, self.velocity,
                   *self.inlet_pos, *self.inlet_dia, *self.shims, *self.shim_dia,
                   *[w for _, c, dd in self.outlets for w in (c, dd)]]
        self.numbers = numbers
        self._setting = False  # True while the page itself sets a box (a clamped value)
        for w in numbers:
            w.on_change("value", self._changed)
        self.save.on_click(self._save)
        self._visibility()
        holes = [row(p, q) for p, q in zip(self.inlet_pos, self.inlet_dia)]
        self.controls = column(
            Div(text=f"<b>start design:</b> {html.escape(self.start.label)}", width=320),
            row(self.d0), self.inlet_count, *holes,
            *[row(c, dd) for _, c, dd in self.outlets],
            self.shim_count, *[row(*self.shims[k:k + 2]) for k in range(0, model.MAX_SHIMS, 2)],
            *[row(*self.shim_dia[k:k + 2]) for k in range(0, len(self.shim_dia), 2)],
            row(self.T, self.air), Div(text="<b>excitation</b> (sinusoid, one cycle)", width=320),
            row(self.amplitude, self.velocity), self.message, self.save_path, self.save, self.save_status,
            width=330)

    def _visibility(self):
        for k, (p, q) in enumerate(zip(self.inlet_pos, self.inlet_dia)):
            p.visible = q.visible = k < int(self.inlet_count.value or 1)
        for k, s in enumerate(self.shims):
            s.visible = k < int(self.shim_count.value or 1)

    def read_drawing(self) -> model.Drawing:
        n, ns = int(self.inlet_count.value or 0), int(self.shim_count.value or 0)
        value = lambda w: float("nan") if w.value is None else float(w.value)  # noqa: E731 (an empty box)
        return model.Drawing(
            d0_mm=value(self.d0), inlet_positions_mm=tuple(value(w) for w in self.inlet_pos[:n]),
            inlet_diameters_mm=tuple(value(w) for w in self.inlet_dia[:n]),
            outlets=tuple((sym, int(c.value or 0), value(dd)) for sym, c, dd in self.outlets),
            shims_mm=tuple(value(w) for w in self.shims[:ns]), T_degC=value(self.T), air_percent=value(self.air),
            amplitude_mm=value(self.amplitude), velocity_m_s=value(self.velocity),
            shim_diameters_mm=tuple(value(w) for w in self.shim_dia))

    # --- plots -------------------------------------------------------------------------------
    def _plots(self):
        st = self.start
        self.loop_src = ColumnDataSource(name="loop_dynamic", data={"x_mm": [], "F_kN": []})
        self.qs_src = ColumnDataSource(name="loop_quasi_static", data={"x_mm": [], "F_kN": []})
        self.points_src = ColumnDataSource(name="fig8_points", data={"x_mm": [], "F_kN": [], "label": []})
        self.holes_src = ColumnDataSource(name="inlet_holes", data={"xs": [], "ys": []})
        f = figure(name="loop_figure", width=WIDTH, height=380, title="F-x loop",
                   x_axis_label="damper displacement x [mm] (extension →)",
                   y_axis_label="damper force F [kN] (tension +)", tools="pan,wheel_zoom,box_zoom,reset,save")
        last = st.loop.excitation.last_cycle()
        f.line(st.loop.excitation.x[last] * 1e3, st.loop.dynamic.force[0, last] / 1e3, color="#999", line_dash="dashed",
               legend_label="start design (dynamic)")
        for _name, env in st.envelopes:
            for side in (env.lower, env.upper):
                y = np.where(np.abs(side) < UNBOUNDED_N, side / 1e3, np.nan)
                f.line(env.x * 1e3, y, color="#2a2", line_width=2, legend_label=f"envelope ({env.branch})")
        f.multi_line("xs", "ys", source=self.holes_src, color="#888", line_dash="dotted",
                     legend_label="inlet holes (x where each is covered)")
        f.line("x_mm", "F_kN", source=self.qs_src, color="#e80", line_dash="dashdot", legend_label="quasi-static")
        f.line("x_mm", "F_kN", source=self.loop_src, color="#16c", line_width=2, legend_label="dynamic")
        f.scatter("x_mm", "F_kN", source=self.points_src, color="black", size=6)
        f.add_layout(LabelSet(x="x_mm", y="F_kN", text="label", source=self.points_src, x_offset=5, y_offset=5))
        f.legend.click_policy = "hide"
        f.legend.label_text_font_size = "9pt"
        f.add_layout(f.legend[0], "right")  # beside the plot: the loop's a-b section is at the top left
        self.loop_fig = f

        self.fv_src = ColumnDataSource(name="fv_peaks", data={"v": [], "ext_kN": [], "comp_kN": []})
        g = figure(name="fv_figure", width=WIDTH // 2, height=280, title="F-v peaks (Fig. 9 sweep)",
                   x_axis_label="velocity amplitude [m/s]", y_axis_label="peak force [kN]", tools="pan,box_zoom,reset")
        sw = st.details.sweep
        g.line(sw["velocity_amplitude_m_s"], sw["peak_extension_force_N"] / 1e3, color="#999", line_dash="dashed",
               legend_label="start design")
        g.line("v", "ext_kN", source=self.fv_src, color="#16c", line_width=2, legend_label="extension")
        g.scatter("v", "ext_kN", source=self.fv_src, color="#16c", size=5)
        g.line("v", "comp_kN", source=self.fv_src, color="#c33", line_width=2, legend_label="compression (|F|)")
        g.legend.location = "top_left"
        self.fv_fig = g

        self.p_src = ColumnDataSource(name="pressures", data={"x_mm": [], "annulus_MPa": [], "bore_MPa": []})
        p = figure(name="pressure_figure", width=WIDTH // 2, height=280, title="chamber pressures (last cycle)",
                   x_axis_label="x [mm]", y_axis_label="gauge pressure [MPa]", tools="pan,box_zoom,reset")
        p.line("x_mm", "annulus_MPa", source=self.p_src, color="#16c", line_width=2, legend_label="annulus (extension)")
        p.line("x_mm", "bore_MPa", source=self.p_src, color="#c33", line_width=2, legend_label="bore (compression)")
        self.rated = Span(location=st.details.figures["rated_pressure"] / 1e6, dimension="width", line_color="black",
                          line_dash="dashed")
        p.add_layout(self.rated)
        p.legend.location = "top_left"
        self.p_fig = p

        self.low_src = ColumnDataSource(name="lowering", data={"t": [], "z_mm": []})
        q = figure(name="lowering_figure", width=WIDTH // 2, height=260, title="pantograph lowering: head height",
                   x_axis_label="time from the lower command [s]", y_axis_label="head height above housed [mm]",
                   tools="pan,box_zoom,reset")
        q.line(st.details.lowering_t, st.details.lowering_z * 1e3, color="#999", line_dash="dashed",
               legend_label="start design")
        q.line("t", "z_mm", source=self.low_src, color="#16c", line_width=2, legend_label="this drawing")
        q.legend.location = "top_right"
        self.low_fig = q
        self.signoff = Div(name="signoff", text="", width=WIDTH // 2)
        self._stack_plots()

    def _stack_plots(self):
        """The shims in a radial section and the valve lift against the chamber pressure."""
        view = model.stack_view(self.start.design)
        self.stack_src = ColumnDataSource(name="shim_stack",
                                          data={k: view[k] for k in ("left", "right", "bottom", "top")})
        self.lift_src = ColumnDataSource(name="lift_curve", data={"P_MPa": view["P_MPa"], "lift_mm": view["lift_mm"]})
        s = figure(name="stack_figure", width=WIDTH // 2, height=220, title="shim stack (radial section, face at 0)",
                   x_axis_label="radius [mm]", y_axis_label="thickness, face to clamp [mm]", tools="pan,box_zoom,reset")
        s.quad(left="left", right="right", bottom="bottom", top="top", source=self.stack_src, fill_color="#9ab",
               line_color="#234")
        s.y_range.flipped = True  # the face shim (on the seat) on top
        v = figure(name="lift_figure", width=WIDTH // 2, height=220, title="valve lift against chamber pressure",
                   x_axis_label="compression-chamber pressure [MPa]", y_axis_label="lift [mm]",
                   tools="pan,box_zoom,reset")
        v.line(view["P_MPa"], view["lift_mm"], color="#999", line_dash="dashed", legend_label="start design")
        v.line("P_MPa", "lift_mm", source=self.lift_src, color="#16c", line_width=2, legend_label="this drawing")
        v.legend.location = "top_left"
        self.stack_fig, self.lift_fig = s, v

    def _show_stack(self, design):
        view = model.stack_view(design)
        self.stack_src.data = {k: view[k] for k in ("left", "right", "bottom", "top")}
        self.lift_src.data = {"P_MPa": view["P_MPa"], "lift_mm": view["lift_mm"]}

    def _show_loop(self, lp: model.Loop):
        ex = lp.excitation
        last = ex.last_cycle()
        x = ex.x[last] * 1e3
        F = lp.dynamic.force[0, last] / 1e3
        self.loop_src.data = {"x_mm": x, "F_kN": F}
        labels = list(lp.points)
        idx = [lp.points[k] for k in labels]
        self.points_src.data = {"x_mm": ex.x[idx] * 1e3, "F_kN": lp.dynamic.force[0, idx] / 1e3, "label": labels}
        holes = lp.design.inlet_positions[0]
        holes = holes[np.isfinite(holes)] * 1e3
        lo, hi = float(np.nanmin(F)), float(np.nanmax(F))
        self.holes_src.data = {"xs": [[h, h] for h in holes], "ys": [[lo, hi]] * len(holes)}
        title = (f"F-x loop: sinusoid {ex.amplitude * 1e3:.3g} mm, {ex.velocity_amplitude:.3g} m/s "
                 f"({ex.frequency:.3g} Hz), {self.drawing.T_degC:g} °C, "
                 f"{self.drawing.air_percent:g} % air")
        if self.loop_fig.title.text != title:  # a new title lays the page out again: only when it changes
            self.loop_fig.title.text = title

    def _show_details(self, lp: model.Loop, det: model.Details):
        self._show_step(lp, vars(det))
        self._show_lowering(det)

    def _show_step(self, lp: model.Loop, got: dict):
        """What a step of the update computed: the quasi-static loop (with the pressures, from the
        dynamic loop), then the F-v peaks."""
        last = lp.excitation.last_cycle()
        x = lp.excitation.x[last] * 1e3
        if "sweep" in got:
            sw = got["sweep"]
            self.fv_src.data = {"v": sw["velocity_amplitude_m_s"].to_numpy(),
                                "ext_kN": sw["peak_extension_force_N"].to_numpy() / 1e3,
                                "comp_kN": np.abs(sw["peak_compression_force_N"].to_numpy()) / 1e3}
        if "quasi_static" not in got:
            return
        self.qs_src.data = {"x_mm": x, "F_kN": got["quasi_static"].force[0, last] / 1e3}
        dyn = lp.dynamic
        if dyn.two_chamber:
            self.p_src.data = {"x_mm": x, "annulus_MPa": dyn.pressure_extension[0, last] / 1e6,
                               "bore_MPa": dyn.pressure_compression[0, last] / 1e6}
        self.rated.location = float(lp.design.params["rated_pressure"][0]) / 1e6

    def _show_lowering(self, det: model.Details):
        self.low_src.data = {"t": det.lowering_t, "z_mm": det.lowering_z * 1e3}
        self.signoff.text = self._signoff_html(det)

    def _signoff_html(self, det: model.Details) -> str:
        rows = model.signoff_rows(det.figures, self.start.details.figures)
        cells = "".join(
            f"<tr><td>{html.escape(r['what'])}</td><td><b>{html.escape(r['value'])}</b></td>"
            f"<td>{html.escape(r['start'])}</td><td style='color:#b00'>{html.escape(r['flag'])}</td></tr>"
            for r in rows)
        return ("<table style='border-collapse:collapse;font-size:12px' border='1' cellpadding='3'>"
                "<tr><th>sign-off figure</th><th>this drawing</th><th>start design</th><th>outside</th></tr>"
                f"{cells}</table>")

    # --- events ------------------------------------------------------------------------------
    def clamp_inputs(self) -> list[str]:
        """Every number box outside its range (:data:`model.RANGES`) set to the nearest end of it;
        what the page says about each."""
        notes = []
        for w in self.numbers:
            if w.value is None:
                continue
            value, note = model.clamp(_range_key(w.name), float(w.value), w.title)
            if note:
                notes.append(note)
                self._setting = True
                try:
                    w.value = int(value) if w.mode == "int" else value
                finally:
                    self._setting = False
        return notes

    def _changed(self, attr, old, new):
        if self._setting:
            return
        notes = self.clamp_inputs()
        self._visibility()
        self.version += 1
        said = "".join(f"<div style='color:#a60'>{html.escape('clamped: ' + n)}</div>" for n in notes)
        try:
            self.drawing = self.read_drawing()
            self.design = model.design_of(self.start.design, self.drawing)
            lp = model.loop(self.design, self.drawing.excitation())
        except InputError as exc:
            self.message.text = said + html.escape("not updated: " + _message(exc))
            self.design = None
            return
        self.message.text = said
        self._show_loop(lp)
        self._show_stack(self.design)  # the shims and their lift curve follow every change
        version = self.version
        self.doc.add_next_tick_callback(lambda: self._later(lp, version, 0, {}))

    def _later(self, lp: model.Loop, version: int, step: int, got: dict):
        """Step ``step`` of the update, one per tick: a change that came in meanwhile is taken
        first, and this update stops (its results would be stale)."""
        if version != self.version:
            return
        model.STEPS[step](lp, got)
        if step + 1 < len(model.STEPS):
            shown = "quasi_static" if model.STEPS[step] is model.quasi_static_step else "sweep"
            self._show_step(lp, {shown: got[shown]})
            self.doc.add_next_tick_callback(lambda: self._later(lp, version, step + 1, got))
        else:
            self._show_lowering(model.finish(lp, got, self.start.envelopes))

    def _save(self):
        design = self.design
        if design is None:
            self.save_status.text = "not saved: the drawing cannot be built (see the message above)"
            return
        try:
            path = model.save_design(design, self.start.design, Path(self.save_path.value.strip()),
                                     start=self.start.label)
        except InputError as exc:
            self.save_status.text = html.escape(f"not saved: {exc}")
            return
        self.save_status.text = (f"saved <code>{html.escape(str(path.resolve()))}</code>; a study reads it with "
                                 f"<code>design: {{base: {html.escape(str(path))}}}</code>")
