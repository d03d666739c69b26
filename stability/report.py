"""The stability report: one self-contained HTML file (and optionally a PDF) a process planner
can hand to the shop floor.

Contents, each section present when its data is given: inputs and provenance (versions, date,
spec), a schematic of the spindle (sections and bearings), bearing stiffness against speed, the
Campbell diagram, tool-tip FRFs at selected speeds, stability lobes (speed-dependent next to
static), the recommended-speeds table, time-domain checks of the top recommendations (force and
displacement traces and spectra) and the model's stated limitations.

The HTML holds its figures as inline SVG (text as paths, no fonts, scripts or style sheets
fetched), so it opens offline in any browser. Files are written atomically: everything is
rendered in memory, written to a temporary file in the target directory and moved into place
with ``os.replace``; a failure leaves no partial report behind. An unwritable output directory
is reported before any work is done.
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from chatterkit import fileio
from chatterkit.errors import InputError
from spindle_dyn.frf.modal_model import ModalModel
from spindle_dyn.frf.speed_dependent import SpeedDependentFRF
from spindle_dyn.frf.types import FRFMatrix
from stability import process_damping_check as _pd_check
import tooling

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable
    from collections.abc import Sequence
    from os import PathLike
    import pandas as pd
    from spindle_dyn.frf.complex_fit import FittedComplexModel
    from stability.cut import Cut
    from stability.recommend import Recommendation
    from stability.results import Lobes
    from stability.robust import RobustLobes
    from stability.sle import SLEMap

LIMITATIONS = [
    "Stability lobes come from the linearised regenerative chatter model (zero-order, "
    "semi-discretization or full-discretization): process damping, which raises the stable depth "
    "at low cutting speeds, is not modelled, so lobes below about 50 m/min are conservative.",
    "Cutting-force coefficients are constant (independent of speed, chip thickness and tool wear) "
    "and come from the literature for the named material; real values scatter by 10-30%. The "
    "depth safety factor is meant to cover this, together with the speed window of each "
    "recommendation.",
    "The workpiece and fixture are rigid; only the tool-point dynamics in x (feed) and y "
    "(normal) enter. Axial and torsional vibration and the helix-induced axial force are ignored "
    "in the stability limit.",
    "Spindle dynamics (when a spindle model is used) rest on assumed dimensions, assumed modal "
    "damping ratios and rigid or assumed holder-spindle and tool-holder joints; thermal growth "
    "of the preload and bearing wear are not modelled. Tap-test the real machine before relying "
    "on a narrow lobe pocket.",
    "Speed-dependent dynamics are interpolated between the computed speeds.",
    "Power and torque are the mechanistic average cutting values; spindle acceleration, friction "
    "in the drive and the feed drives' power are not included beyond the stated spindle "
    "efficiency.",
    "The time-domain checks simulate a finite number of revolutions with the stated chatter "
    "metric threshold; runout and tool deflection-dependent chip thinning are not included.",
]

#: The stylesheet every chatterkit HTML page shares (the lobe report, the spindle report and the
#: listening page add their own few classes after it).
BASE_CSS = """\
body { font-family: sans-serif; max-width: 60em; margin: 1.5em auto; padding: 0 1em; color: #222; line-height: 1.4; }
h1 { font-size: 1.5em; border-bottom: 2px solid #246; padding-bottom: .2em; }
h2 { font-size: 1.2em; margin-top: 1.8em; color: #246; }
table { border-collapse: collapse; font-size: .85em; margin: .6em 0; }
th, td { border: 1px solid #bbb; padding: .2em .5em; text-align: right; }
th { background: #eef2f7; }
td.text, th.text { text-align: left; }
figure { margin: 1em 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: .85em; color: #555; }
"""

_TEMPLATE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="chatterkit {{ versions['chatterkit'] }}">
<title>{{ title }}</title>
<style>
""" + BASE_CSS + r"""pre { background: #f6f6f6; padding: .6em; font-size: .8em; overflow-x: auto; }
.note { font-size: .85em; color: #555; }
.best td { font-weight: bold; }
nav ol { font-size: .9em; }
</style>
</head>
<body>
<h1>{{ title }}</h1>
<p class="note">Generated {{ generated }} by chatterkit {{ versions['chatterkit'] }}.
{% if summary %}{{ summary }}{% endif %}</p>
<nav><ol>
{% for s in sections %}<li><a href="#{{ s.id }}">{{ s.title }}</a></li>
{% endfor %}</ol></nav>
{% for s in sections %}
<section id="{{ s.id }}">
<h2>{{ loop.index }}. {{ s.title }}</h2>
{% if s.text %}<p>{{ s.text }}</p>{% endif %}
{% if s.table %}
<table>
<thead><tr>{% for c in s.table.columns %}<th class="{{ 'text' if c in s.table.text_columns else '' }}">{{ c }}</th>{% endfor %}</tr></thead>
<tbody>
{% for row in s.table.rows %}<tr{% if s.table.highlight_first and loop.first %} class="best"{% endif %}>{% for c in s.table.columns %}<td class="{{ 'text' if c in s.table.text_columns else '' }}">{{ row[c] }}</td>{% endfor %}</tr>
{% endfor %}</tbody>
</table>
{% endif %}
{% for f in s.figures %}
<figure id="{{ f.id }}">{{ f.svg | safe }}
<figcaption>{{ f.caption }}</figcaption></figure>
{% endfor %}
{% if s.bullets %}<ul>{% for it in s.bullets %}<li>{{ it }}</li>{% endfor %}</ul>{% endif %}
{% if s.pre %}<pre>{{ s.pre }}</pre>{% endif %}
</section>
{% endfor %}
<script>
(function () {
  var svgs = document.querySelectorAll("figure svg");
  var bad = 0;
  for (var i = 0; i < svgs.length; i++) {
    var b = svgs[i].getBBox ? svgs[i].getBBox() : null;
    if (!b || !(b.width > 0 && b.height > 0)) { bad++; }
  }
  document.body.setAttribute("data-figures", String(svgs.length));
  document.body.setAttribute("data-bad-figures", String(bad));
})();
</script>
</body>
</html>
"""


@dataclass(frozen=True)
class ReportFiles:
    """What :func:`report` wrote.

    Attributes
    ----------
    html : pathlib.Path
        The HTML report.
    pdf : pathlib.Path or None
        The PDF, when asked for.
    n_figures : int
        Number of figures.
    sections : tuple of str
        Section titles, in order.
    """

    html: Path
    pdf: Path | None
    n_figures: int
    sections: tuple


#: The first limitation, replaced when the cut carries process damping (issue 19).
LIMITATION_PROCESS_DAMPING_ON = (
    "Stability lobes come from the linearised regenerative chatter model with process damping "
    "(indentation of the flank wear land, c = C a l^2 / (4 V)): the extra depth at low cutting "
    "speed is only as good as the coefficient C and the wear land l, which scatter by a factor "
    "of about two between studies; at very low speed the linear model may find no limit at all "
    "(the real flank contact is one-sided), so confirm depths far above the plain lobes by a "
    "cutting test; the zero-order method does not model it.")


def process_damping_statement(cut, source: str | None = None) -> str:
    """One paragraph on the process damping of a cut, for the report.

    Parameters
    ----------
    cut : stability.Cut or None
        The cut the lobes are for.
    source : str, optional
        Where the coefficient comes from (default: the matching ``tooling.material_library``
        entry when the coefficient is one of its values, else "given by the user").

    Returns
    -------
    str
        States whether process damping is on, with the coefficient, wear land and source; when
        off, that the lobes are conservative at low cutting speeds.
    """
    c = getattr(cut, "process_damping", None)
    if cut is None or c is None or c == 0.0:
        return ("Process damping is off (no indentation coefficient given): the lobes are those of "
                "the regenerative model alone and are conservative at low cutting speeds (below "
                "about 50-100 m/min in steels, titanium and nickel alloys), where the flank of the "
                "tool damps the vibration. Give [material] process_damping (N/m^3, or \"library\") "
                "to include it.")
    if source is None:
        hits = [m for m in tooling.material_library.values()
                if getattr(m, "process_damping", None) == c]
        source = (f"{hits[0].name}: {hits[0].process_damping_source} ({hits[0].process_damping_status} value)"
                  if hits else "given by the user")
    return (f"Process damping is on: indentation coefficient C = {c:.3g} N/m^3, flank wear land "
            f"l = {cut.wear_land * 1e3:.3g} mm; the equivalent damping c = C a l^2 / (4 V) along the "
            f"chip normal grows with the axial depth a and falls with the cutting speed V "
            f"(Tyler & Schmitz 2013; Budak & Tunc 2010). Source of C: {source}.")


def _versions():
    out = {}
    for name in ("chatterkit", "numpy", "scipy", "numba", "pandas", "matplotlib", "jinja2"):
        try:
            mod = __import__(name)
            out[name] = getattr(mod, "__version__", "?")
        except Exception:  # pragma: no cover - optional
            out[name] = "not installed"
    out["python"] = platform.python_version()
    out["platform"] = platform.platform()
    return out


def output_paths(path, pdf: bool = False):
    """Resolve the report's HTML (and PDF) paths and check the directory is writable.

    Parameters
    ----------
    path : str or os.PathLike
        A directory (the report goes to ``DIR/report.html``) or a file name ending in ``.html``.
    pdf : bool
        Also return the PDF path (same name, ``.pdf``).

    Returns
    -------
    html, pdf : pathlib.Path, pathlib.Path or None

    Raises
    ------
    InputError
        When the directory cannot be created or written to (checked by creating and removing a
        temporary file in it).
    """
    p = Path(path)
    if p.suffix.lower() in (".html", ".htm"):
        directory, html = p.parent, p
    else:
        directory, html = p, p / "report.html"
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError("output directory", str(directory),
                         f"a directory that can be created ({exc.strerror or exc})") from None
    if not directory.is_dir():
        raise InputError("output directory", str(directory), "a directory (a file of that name exists)")
    try:
        fd, probe = tempfile.mkstemp(dir=directory, prefix=".chatterkit-probe-")
        os.close(fd)
        os.remove(probe)
    except OSError as exc:
        raise InputError("output directory", str(directory),
                         f"a writable directory ({exc.strerror or exc})") from None
    html = fileio.output_target(html)
    if html.exists() and not os.access(html, os.W_OK):
        raise InputError("output file", str(html), "a file that can be replaced")
    pdf_path = fileio.output_target(html.with_suffix(".pdf")) if pdf else None
    return html, pdf_path


def atomic_write_text(path, text: str, encoding: str = "utf-8"):
    """Write ``text`` to ``path`` atomically (temporary file in the same directory, then
    ``os.replace``); on failure nothing is left behind. See :func:`chatterkit.fileio.atomic_write`
    (a symlink to a regular file is written through; a FIFO, a device or a dangling link is
    refused; a failed write raises ``InputError``).

    Parameters
    ----------
    path : str or os.PathLike
        Target file.
    text : str
        Contents.
    encoding : str
        Text encoding.
    """
    return fileio.atomic_write_text(path, text, encoding=encoding)


def format_rpm(rpm) -> str:
    """A spindle speed for people: whole rev/min (``"10460"``); ``"-"`` when not a number.

    Parameters
    ----------
    rpm : float
        Speed (rev/min).

    Returns
    -------
    str
    """
    f = _number(rpm)
    return f if isinstance(f, str) else f"{f:.0f}"


def format_mm(metres) -> str:
    """A length given in m, written in mm with the digits a machine setting has.

    Two decimals (0.01 mm) from 0.1 mm up (``"3.25"``, ``"12.50"``), three significant digits
    below (``"0.0452"``); never an exponent.

    Parameters
    ----------
    metres : float
        Length (m), for example an axial or radial depth of cut.

    Returns
    -------
    str
        The length in mm.
    """
    f = _number(metres)
    if isinstance(f, str):
        return f
    mm = f * 1e3
    if mm == 0.0:
        return "0"
    if abs(mm) >= 0.1:
        return f"{mm:.2f}"
    return np.format_float_positional(mm, precision=3, unique=False, fractional=False, trim="-")


def format_ratio(v) -> str:
    """A dimensionless margin (lobe depth over the recommended depth), two decimals.

    Parameters
    ----------
    v : float
        The ratio.

    Returns
    -------
    str
    """
    f = _number(v)
    return f if isinstance(f, str) else f"{f:.2f}"


def _number(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    if not np.isfinite(f):
        return "-" if np.isnan(f) else ("inf" if f > 0 else "-inf")
    return f


def _fmt(v, digits=4):
    if isinstance(v, str):
        return v
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    if not np.isfinite(f):
        return "-" if np.isnan(f) else "inf"
    if f == 0:
        return "0"
    return f"{f:.{digits}g}"


def _recommendation_table(rec):
    cols = ["rank", "rpm", "axial depth (mm)", "radial depth (mm)", "feed (mm/min)",
            "MRR (cm3/min)", "power (kW)", "torque (N m)", "lobe depth (mm)", "depth margin",
            "speed margin (rpm)", "reason", "sd check (mm)", "time domain"]
    rows = []
    for r in rec.rows:
        rows.append({
            "rank": r["rank"], "rpm": format_rpm(r["rpm"]), "axial depth (mm)": format_mm(r["axial_depth"]),
            "radial depth (mm)": format_mm(r["radial_depth"]), "feed (mm/min)": f"{r['feed_mm_min']:.0f}",
            "MRR (cm3/min)": f"{r['mrr_cm3_min']:.1f}", "power (kW)": f"{r['power_w'] / 1e3:.2f}",
            "torque (N m)": f"{r['torque_nm']:.1f}", "lobe depth (mm)": format_mm(r["lobe_axial_depth"]),
            "depth margin": format_ratio(r["depth_margin"]), "speed margin (rpm)": format_rpm(r["speed_margin_rpm"]),
            "reason": r["reason"], "sd check (mm)": format_mm(r["check_axial_depth"]),
            "time domain": r["time_domain"]})
    return {"columns": cols, "rows": rows, "text_columns": {"reason", "time domain"},
            "highlight_first": True}


def _sle_table(rec):
    """SLE and deflection of each recommendation (when recommend computed them), else None."""
    if rec is None or not rec.settings.get("sle_checked") or not rec.rows:
        return None
    cols = ["rank", "rpm", "axial depth (mm)", "SLE (um)", "deflection (um)", "reason"]
    rows = [{"rank": r["rank"], "rpm": format_rpm(r["rpm"]), "axial depth (mm)": format_mm(r["axial_depth"]),
             "SLE (um)": f"{r['surface_location_error'] * 1e6:.2f}",
             "deflection (um)": f"{r['deflection'] * 1e6:.2f}", "reason": r["reason"]}
            for r in rec.rows]
    return {"columns": cols, "rows": rows, "text_columns": {"reason"}, "highlight_first": True}


#: The limit a recommendation's ``reason`` names (issue 18: the binding limit in the SLE table).
BINDING_LIMIT = {"lobe pocket": "stability (chatter)", "speed-limited": "stability (chatter), at the top speed",
                 "power-limited": "spindle power", "torque-limited": "spindle torque",
                 "depth-limited": "axial depth", "SLE-limited": "surface location error",
                 "deflection-limited": "tool deflection"}


def _sle_points_table(points):
    """SLE, deflection and the binding limit of every recommendation."""
    cols = ["rank", "rpm", "axial depth (mm)", "feed direction (deg)", "SLE (um)", "deflection (um)",
            "binding limit"]
    rows = []
    for p in points:
        ang = p.get("feed_angle_deg")
        rows.append({"rank": p["rank"], "rpm": format_rpm(p["rpm"]), "axial depth (mm)": format_mm(p["axial_depth"]),
                     "feed direction (deg)": ang if isinstance(ang, str) else f"{ang:g}",
                     "SLE (um)": f"{p['sle'] * 1e6:.2f}", "deflection (um)": f"{p['deflection'] * 1e6:.2f}",
                     "binding limit": BINDING_LIMIT.get(p["reason"], p["reason"])})
    return {"columns": cols, "rows": rows, "text_columns": {"binding limit", "feed direction (deg)"},
            "highlight_first": True}


def worst_direction_line(worst_direction) -> str:
    """The report's line on the worst feed direction of a contour.

    Parameters
    ----------
    worst_direction : dict
        ``feed_angles_deg``, ``overall`` and ``at_best`` (None or dicts of
        :func:`stability.worst_feed_direction`).

    Returns
    -------
    str
        For example ``"Feed directions 0, 90 deg: worst feed direction: 90 deg, limiting depth
        1.23 mm at 9,870 rpm; ..."``.
    """
    ov = worst_direction["overall"]
    text = (f"Feed directions {', '.join(f'{a:g}' for a in worst_direction['feed_angles_deg'])} deg "
            f"(recommended speeds are safe in all of them): worst feed direction: "
            f"{ov['feed_angle_deg']:g} deg, limiting depth {format_mm(ov['axial_depth'])} mm at "
            f"{format_rpm(ov['rpm'])} rpm")
    at = worst_direction.get("at_best")
    if at is not None:
        text += (f"; at the top recommendation's speed ({format_rpm(at['rpm'])} rpm) the worst is "
                 f"{at['feed_angle_deg']:g} deg, critical depth {format_mm(at['axial_depth'])} mm")
    return text + "."


def sle_section_text(rec, sle_points=None, worst_direction=None) -> str:
    """Text of the SLE section: method, limits and the binding limit of the top recommendation."""
    text = ("Frequency-domain surface location error and tool deflection of the stable cut "
            "(Schmitz & Mann 2006: the tooth-passing force harmonics times the tool-point FRF). "
            "These are exact within the linear model; the time-domain simulation's own SLE is first "
            "order in its time step (up to 37 % off at its default 64 steps per tooth in our checks, "
            "see stability.simulate) and is not used here. ")
    if rec is not None:
        lim = rec.limits
        parts = []
        if lim.max_sle_m is not None:
            parts.append(f"|SLE| <= {lim.max_sle_m * 1e6:g} um")
        if lim.max_deflection_m is not None:
            parts.append(f"deflection <= {lim.max_deflection_m * 1e6:g} um")
        text += ("Limits applied to the recommendations: " + ", ".join(parts) + ". ") if parts else \
            "No SLE or deflection limit was set ([limits] max_sle_m, max_deflection_m). "
        if rec.rows:
            text += f"The top recommendation is limited by {BINDING_LIMIT.get(rec.rows[0]['reason'], rec.rows[0]['reason'])}."
    return text


def _robust_table(robust, rec=None, n_rows=8):
    """Recommendations with their P(stable) (when given), else the quantiles at a few speeds."""
    if rec is not None and rec.rows:
        cols = ["rank", "rpm", "axial depth (mm)", "P(stable)", "P low (95 %)", "median depth (mm)"]
        rows = []
        for r in rec.rows:
            p = r.get("probability_stable")
            if p is None:
                try:
                    p = robust.probability_stable(r["rpm"], r["axial_depth"])
                except ValueError:
                    p = float("nan")
            lo = r.get("probability_low", float("nan"))
            med = float(np.interp(r["rpm"], robust.rpm, robust.quantiles[0.5]))
            rows.append({"rank": r["rank"], "rpm": format_rpm(r["rpm"]),
                         "axial depth (mm)": format_mm(r["axial_depth"]), "P(stable)": _fmt(p, 4),
                         "P low (95 %)": _fmt(lo, 4), "median depth (mm)": format_mm(med)})
        return {"columns": cols, "rows": rows, "text_columns": set(), "highlight_first": True}
    qs = sorted(robust.quantiles)
    cols = ["rpm", "nominal depth (mm)"] + [f"q{100 * q:g} depth (mm)" for q in qs]
    idx = np.unique(np.linspace(0, robust.rpm.size - 1, min(n_rows, robust.rpm.size)).round().astype(int))
    rows = [dict({"rpm": f"{robust.rpm[i]:.0f}", "nominal depth (mm)": format_mm(robust.nominal_axial_depth[i])},
                 **{f"q{100 * q:g} depth (mm)": format_mm(robust.quantiles[q][i]) for q in qs})
            for i in idx]
    return {"columns": cols, "rows": rows, "text_columns": set(), "highlight_first": False}


def _lobe_table(lob, n_rows=10):
    """Lobes at up to ``n_rows`` evenly spaced speeds, with the error estimate of each depth."""
    cols = ["rpm", "axial depth (mm)", "depth error (mm)", "examined to (mm)"]
    rpm = np.asarray(lob.rpm, float)
    depth = np.asarray(lob.axial_depth, float)
    err = np.asarray(getattr(lob, "depth_error", np.zeros(rpm.size)), float)
    top = np.asarray(getattr(lob, "searched_depth_max", np.full(rpm.size, lob.depth_max)), float)
    idx = np.unique(np.linspace(0, rpm.size - 1, min(n_rows, rpm.size)).round().astype(int))
    rows = [{"rpm": f"{rpm[i]:.0f}", "axial depth (mm)": format_mm(depth[i]),
             "depth error (mm)": format_mm(err[i]), "examined to (mm)": format_mm(top[i])}
            for i in idx]
    return {"columns": cols, "rows": rows, "text_columns": set(), "highlight_first": False}


def _kv_table(items, key="quantity", value="value"):
    return {"columns": [key, value], "rows": [{key: k, value: _fmt(v)} for k, v in items],
            "text_columns": {key, value}, "highlight_first": False}


# ---- issue 14: modal fit of a measured tool point (self-contained block)
def _modal_fit_table(fit, model):
    """Per mode: frequency and damping with their standard errors, share, local error."""
    cols = ["mode", "freq (Hz)", "+- (Hz)", "damping (%)", "+- (%)", "share (%)", "local error (%)"]
    rows = []
    for r in range(model.freq_hz.size):
        rows.append({"mode": str(r + 1), "freq (Hz)": f"{model.freq_hz[r]:.1f}",
                     "+- (Hz)": _fmt(fit.freq_std_hz[r], 2),
                     "damping (%)": f"{100 * model.damping_ratio[r]:.3f}",
                     "+- (%)": _fmt(100 * fit.damping_ratio_std[r], 2),
                     "share (%)": f"{100 * fit.share[r]:.1f}",
                     "local error (%)": f"{100 * fit.local_error[r]:.2f}"})
    return {"columns": cols, "rows": rows, "text_columns": set(), "highlight_first": False}


def _modal_fit_plan(model, rp, plan):
    """Add the fit overlay and the stabilization diagram to ``plan``; the section (without its
    figures) or None when there is no fitted model."""
    fit = getattr(model, "fit", None)
    if fit is None or not hasattr(fit, "share"):
        return None
    plan.append(("modalfit", "Modal fit of the measured tool point",
                 "Measured receptance (dots), complex-mode fit (line) and residual (grey) in "
                 "magnitude (top) and phase (bottom), per measured component.",
                 lambda: rp.figure_modal_fit(fit)))
    if getattr(fit, "stabilization", None) is not None:
        plan.append(("stabdiagram", "Stabilization diagram",
                     "LSCF poles over model order (+ stable in frequency and damping, x in frequency "
                     "only, o new); green: the poles picked as physical; black: |H| of the measured "
                     "direct components.", lambda: rp.figure_stabilization(fit.stabilization)))
    comp = getattr(fit, "component_error", None)
    errs = (", ".join(f"{c} {100 * e:.2f} %" for c, e in comp.items()) if comp else "")
    text = (f"{model.freq_hz.size} complex modes fitted to the measurement "
            + ("jointly (poles shared by all components) " if comp else "")
            + f"in {fit.iterations} evaluations: relative error {100 * fit.relative_error:.2f} %"
            + (f" ({errs})" if errs else "")
            + f" at a measurement noise of about {100 * fit.noise_level:.2f} %. Per mode: the standard "
            "errors from the Jacobian, the share of the mode in the fit and the relative residual "
            "within +-3 half-power bandwidths.")
    return {"id": "modalfit", "title": "Modal fit of the measured tool point", "text": text,
            "table": _modal_fit_table(fit, model),
            "bullets": ["Fit warning: " + w for w in fit.warnings] or None}


def _frfs_at(dynamics, frf_rpm, freq_hz):
    """(freq_hz, [H (n,2,2)], [labels]) for the FRF figure."""

    if isinstance(dynamics, SpeedDependentFRF):
        speeds = frf_rpm
        if speeds is None:
            r = dynamics.rpm
            speeds = sorted({float(r[0]), float(r[len(r) // 2]), float(r[-1])})
        hs, labels = [], []
        for n in speeds:
            i = int(np.argmin(np.abs(dynamics.rpm - n)))
            if abs(dynamics.rpm[i] - n) <= 1e-9 * max(1.0, n):
                hs.append(dynamics.values[i])
            else:
                hs.append(dynamics.at(n).matrix)
            labels.append(f"{n:.0f} rpm")
        return dynamics.freq_hz, hs, labels
    if isinstance(dynamics, ModalModel):
        f = freq_hz if freq_hz is not None else np.linspace(0.0, 2.5 * dynamics.freq_hz.max(), 2000)
        return f, [dynamics.receptance(f)], [dynamics.label or "modal model"]
    if isinstance(dynamics, FRFMatrix):
        return dynamics.freq_hz, [dynamics.matrix], [dynamics.label or "measured"]
    raise InputError("dynamics", type(dynamics).__name__, "SpeedDependentFRF, ModalModel or FRFMatrix")


def report(path: str | PathLike, *, recommendation: Recommendation | None = None,
           lobes: Lobes | None = None, static_lobes: Lobes | None = None,
           dynamics: ModalModel | FRFMatrix | SpeedDependentFRF | None = None,
           frf_rpm: Sequence[float] | None = None, campbell: pd.DataFrame | None = None,
           bearing_stiffness: pd.DataFrame | None = None, schematic: dict | None = None,
           inputs: Sequence[tuple[str, object]] | dict | None = None, spec_text: str | None = None,
           title: str = "chatterkit stability report", summary: str | None = None,
           pdf: bool = False, limitations: Sequence[str] | None = None,
           max_rpm: float | None = None, progress: Callable | None = None,
           modal_fit: FittedComplexModel | None = None, sle: SLEMap | None = None,
           cut: Cut | None = None, process_damping_source: str | None = None,
           sle_points: Sequence[dict] | None = None, worst_direction: dict | None = None,
           robust: RobustLobes | None = None, bearing_loads: pd.DataFrame | None = None,
           model_check: Sequence[dict] | None = None,
           extra_sections: Sequence[dict] | None = None) -> ReportFiles:
    """Write the stability report as one self-contained HTML file (and optionally a PDF).

    Parameters
    ----------
    path : str or os.PathLike
        Output directory (writes ``report.html`` in it) or an ``.html`` file name. The directory
        is created if needed and checked for write access before anything else is done.
    recommendation : stability.recommend.Recommendation, optional
        Ranked operating points; its ``simulations`` feed the time-domain section.
    lobes : stability.Lobes, optional
        Stability lobes (with the dynamics of each speed when speed-dependent).
    static_lobes : stability.Lobes, optional
        Lobes with the standstill (0 rpm) dynamics, drawn next to ``lobes``.
    dynamics : SpeedDependentFRF, ModalModel or FRFMatrix, optional
        Tool-tip dynamics for the FRF figure.
    frf_rpm : sequence of float, optional
        Speeds (rev/min) at which to draw the tool-tip FRFs (default: first, middle, last).
    campbell : pandas.DataFrame, optional
        Campbell diagram: columns rpm, mode, freq_hz (Hz), optionally whirl.
    bearing_stiffness : pandas.DataFrame, optional
        Columns rpm, bearing, k_radial, k_axial (N/m).
    schematic : dict, optional
        Spindle geometry for the schematic (see
        :func:`stability.report_plots.figure_schematic`).
    inputs : sequence of (str, object) or dict, optional
        Input quantities listed in the provenance section.
    spec_text : str, optional
        The input specification (for example the TOML file), reproduced verbatim.
    title : str, optional
        Report title.
    summary : str, optional
        One-paragraph summary under the title.
    pdf : bool, optional
        Also write ``report.pdf`` next to the HTML (matplotlib PdfPages).
    limitations : sequence of str, optional
        Stated limitations; default :data:`LIMITATIONS` (extra ones may be appended by passing
        ``LIMITATIONS + [...]``).
    max_rpm : float, optional
        Spindle speed limit drawn on the Campbell diagram (rev/min).
    progress : callable, optional
        ``progress(done, total, label)`` while figures are drawn.
    modal_fit : FittedComplexModel, optional
        A model fitted to a measured tool point (:func:`spindle_dyn.fit_modal_matrix` or
        :func:`spindle_dyn.fit_modal`): its section shows the fit overlay (measurement, fit,
        residual in magnitude and phase), the stabilization diagram, the relative error and the
        per-mode quality table.
    sle : stability.sle.SLEMap, optional
        Surface location error map (:func:`stability.sle_map`): its contours are drawn on the
        lobes, with the SLE and deflection of every recommendation when ``recommend`` computed
        them (``MachineLimits.max_sle_m`` / ``max_deflection_m``).
    cut : stability.Cut, optional
        The cut of the lobes, for the process-damping statement (default: the first cut of
        ``recommendation``). The report says whether process damping is on, with its
        coefficient and source, or that it is off and the lobes are conservative at low speed.
    process_damping_source : str, optional
        Where the process-damping coefficient comes from (see :func:`process_damping_statement`).
    sle_points : sequence of dict, optional
        SLE and deflection of every recommendation (keys ``rank``, ``rpm``, ``axial_depth``,
        ``sle``, ``deflection`` in m, ``feed_angle_deg``, ``reason``), as
        :func:`chatterkit.app.pipeline.compute_sle` gives them; listed in the SLE section with
        the binding limit of each (in place of the table of ``recommendation``).
    worst_direction : dict, optional
        The worst feed direction of a contour (``overall`` and ``at_best``, each from
        :func:`stability.worst_feed_direction`, and ``feed_angles_deg``): one line in the
        recommendations section (:func:`worst_direction_line`).
    robust : stability.RobustLobes, optional
        Robust lobes (:func:`stability.robust_lobes`): a section with the band of the critical
        depth, the P(stable) contours and the probability of each recommendation (issue 20).
    bearing_loads : pandas.DataFrame, optional
        Peak ball loads and contact pressures in the cut of the top recommendations
        (:func:`chatterkit.app.pipeline.bearing_loads_in_cut`, from
        :func:`stability.simulate_spindle`): the "Bearing loads in the cut" section, with every
        bearing above its contact-pressure limit flagged.
    model_check : sequence of dict, optional
        The modal tool-point model behind the lobes against the spindle model's full receptance
        at each recommendation (:func:`chatterkit.app.pipeline.tool_point_model_check`): a
        section listing both zero-order limits, with the optimistic rows flagged.
    extra_sections : sequence of dict, optional
        Further sections built by the caller (keys ``id``, ``title`` and any of ``text``,
        ``table``, ``bullets``, ``figures`` with inline SVG, ``pre``), placed before the
        limitations: the application's "Measured vs predicted (tap test)" section
        (:func:`chatterkit.app.pipeline.measured_report_section`).

    Returns
    -------
    ReportFiles
        Paths written, number of figures and section titles.
    """
    import jinja2

    from stability import report_plots as rp

    html_path, pdf_path = output_paths(path, pdf=pdf)    # fail before any work
    if isinstance(inputs, dict):
        inputs = list(inputs.items())
    versions = _versions()
    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")

    # ---- figures (built lazily so progress can be reported)
    plan = []   # (section id, section title, caption, builder)
    if schematic is not None:
        plan.append(("spindle", "Spindle", "Spindle schematic: shaft (blue) and housing (grey) "
                     "sections, bearings (orange), rigid disks (green), output points (red).",
                     lambda: rp.figure_schematic(schematic)))
    if bearing_stiffness is not None:
        plan.append(("bearings", "Bearing stiffness against speed",
                     "Radial and axial stiffness of each bearing at the operating point of each "
                     "speed (centrifugal and gyroscopic ball loads included).",
                     lambda: rp.figure_bearing_stiffness(bearing_stiffness)))
    if campbell is not None:
        plan.append(("campbell", "Campbell diagram",
                     "Natural frequencies against spindle speed with the bearing stiffness updated "
                     "at each speed; dotted: once-per-revolution excitation.",
                     lambda: rp.figure_campbell(campbell, max_rpm=max_rpm)))
    if dynamics is not None:
        f, hs, labels = _frfs_at(dynamics, frf_rpm, None)
        plan.append(("frf", "Tool-tip FRFs", "Tool-tip receptance in x (feed) and y at "
                     + ", ".join(labels) + ".", lambda: rp.figure_frfs(f, hs, labels)))
    fit_section = _modal_fit_plan(modal_fit, rp, plan)
    if lobes is not None:
        cap = ("Stability lobes: critical axial depth against speed"
               + (" with the dynamics of each speed (blue) next to the standstill dynamics (grey)"
                  if static_lobes is not None else "")
               + (". Dashed: allowed depth after the safety factor, speed window and power/torque "
                  "limits; black dots: recommendations (rank numbers)." if recommendation is not None else ".")
               + " Below: chatter frequency at the limit.")
        plan.append(("lobes", "Stability lobes", cap,
                     lambda: rp.figure_lobes(lobes, static_lobes, recommendation)))
    if sle is not None:        # surface location error (issue 18)
        plan.append(("sle", "Surface location error",
                     f"Surface location error (um, positive = material left) of the stable "
                     f"forced vibration, frequency domain, {sle.direction} milling, feed "
                     f"{sle.feed_per_tooth * 1e3:.3g} mm/tooth, feed direction "
                     f"{sle.feed_angle_deg:g} deg; it holds below the lobes (blue) only.",
                     lambda: rp.figure_sle(sle, lobes, recommendation)))
    if robust is not None:     # robust lobes (issue 20)
        from stability.plot_robust import figure_robust_lobes

        qs = sorted(robust.quantiles)
        plan.append(("robust", "Robust lobes: probability of a chatter-free cut",
                     f"Critical axial depth with uncertain inputs ({', '.join(robust.parameter_names)}): "
                     f"band between the {100 * qs[0]:g} % and {100 * qs[-1]:g} % quantiles, median "
                     f"(blue), nominal inputs (dashed), contours of P(stable) (red); black dots: "
                     f"recommendations with their probability.",
                     lambda: figure_robust_lobes(robust, recommendation)))
    sims = []
    if recommendation is not None:
        for rank, res in sorted(recommendation.simulations.items())[:3]:
            row = recommendation.rows[rank - 1]
            cut = next(c for c in recommendation.cuts if c.radial_depth == row["radial_depth"])
            cap = (f"Rank {rank}: {format_rpm(row['rpm'])} rpm, axial depth {format_mm(row['axial_depth'])} mm, "
                   f"radial depth {format_mm(row['radial_depth'])} mm: forces and tool displacement over "
                   f"the last revolutions and their spectra (steady-state half).")
            sims.append((cap, (lambda res=res, row=row, cut=cut, rank=rank:
                               rp.figure_time_check(res, row["rpm"], cut.tool.flutes,
                                                    title=f"rank {rank}: {row['rpm']:.0f} rpm"))))

    total = len(plan) + len(sims)
    done = 0
    figs_for_pdf = []
    built = {}

    def _build(fid, builder):
        nonlocal done
        fig = builder()
        svg = rp.figure_to_svg(fig, prefix=f"{fid}-")
        if pdf_path is not None:
            figs_for_pdf.append(fig)
        done += 1
        if progress:
            progress(done, total, "report figures")
        return svg

    for sid, _, _, builder in plan:
        built[sid] = _build(sid, builder)
    sim_svgs = [(_build(f"td{k}", b), cap) for k, (cap, b) in enumerate(sims)]

    # ---- sections
    sections = []
    prov = [("date", now), ("command", " ".join(sys.argv) if sys.argv and sys.argv[0] else "python API")]
    prov += [(f"{k} version", v) for k, v in versions.items()]
    sections.append({"id": "inputs", "title": "Inputs and provenance",
                     "table": _kv_table(list(inputs or []) + prov), "figures": [],
                     "pre": spec_text or "", "text": "Input specification below." if spec_text else ""})
    for sid, stitle, cap, _ in plan:
        if sid in ("lobes", "modalfit", "stabdiagram", "sle"):
            continue
        sections.append({"id": sid, "title": stitle, "figures": [{"id": f"fig-{sid}", "svg": built[sid],
                                                                  "caption": cap}]})
    if fit_section is not None:
        fit_section["figures"] = [{"id": f"fig-{sid}", "svg": built[sid], "caption": cap}
                                  for sid, _, cap, _ in plan if sid in ("modalfit", "stabdiagram")]
        sections.append(fit_section)
    if "lobes" in built:
        cap = next(p[2] for p in plan if p[0] == "lobes")
        sections.append({"id": "lobes", "title": "Stability lobes", "table": _lobe_table(lobes),
                         "figures": [{"id": "fig-lobes", "svg": built["lobes"], "caption": cap}]})
    if recommendation is not None:
        st = recommendation.settings
        lim = recommendation.limits
        text = (f"Ranked by metal removal rate. Feed per tooth {st['feed_per_tooth'] * 1e3:.3g} mm; "
                f"depth safety factor {st['depth_safety_factor']:g} (the stable limit is at least "
                f"this many times the recommended depth, checked by {st['verify_method'] or 'the lobes'}"
                f" at the speed and at +-{st['speed_tolerance'] * 100:g}% of it); "
                f"max {lim.max_rpm:.0f} rpm, spindle power {_fmt(lim.power_w / 1e3)} kW at "
                f"{lim.spindle_efficiency:.0%} efficiency.")
        if st.get("min_probability") is not None:      # recommend(uncertainty=...) (issue 20)
            text += (f" Depths chosen by probability instead of a blanket factor: each is stable "
                     f"with probability >= {st['min_probability']:g} under the uncertain inputs "
                     f"({', '.join(st.get('uncertain_parameters', []))}; "
                     f"{st.get('uncertainty_method')}, {st.get('uncertainty_samples')} samples).")
        if not recommendation.rows:
            text += " No feasible operating point was found within the limits."
        if worst_direction is not None:           # a contour of feed directions (issue 18)
            text += " " + worst_direction_line(worst_direction)
        sections.append({"id": "recommendations", "title": "Recommended speeds",
                         "table": _recommendation_table(recommendation), "text": text, "figures": []})
        if sim_svgs:
            sections.append({"id": "timedomain", "title": "Time-domain checks",
                             "text": (f"Time-domain milling simulation of the top recommendations "
                                      f"({st['revolutions']} revolutions"
                                      + (f", {st['steps_per_tooth']} steps per tooth" if st['steps_per_tooth'] else "")
                                      + "). Stable cuts show forced vibration at the "
                                      f"tooth-passing harmonics only."),
                             "figures": [{"id": f"fig-td{k}", "svg": s, "caption": c}
                                         for k, (s, c) in enumerate(sim_svgs)]})
    if "robust" in built:      # robust lobes section (issue 20)
        cap = next(p[2] for p in plan if p[0] == "robust")
        sections.append({"id": "robust", "title": "Robust lobes: probability of a chatter-free cut",
                         "table": _robust_table(robust, recommendation),
                         "text": (f"Engine {robust.method} ({robust.n_samples} samples, seed "
                                  f"{robust.seed}) on {robust.lobe_method} lobes"
                                  + (f"; {len(robust.lost_samples)} samples lost with their chunk"
                                     if robust.lost_samples else "") + "."),
                         "figures": [{"id": "fig-robust", "svg": built["robust"], "caption": cap}]})
    if "sle" in built:         # surface location error section (issue 18)
        cap = next(p[2] for p in plan if p[0] == "sle")
        sections.append({"id": "sle", "title": "Surface location error",
                         "table": _sle_points_table(sle_points) if sle_points else _sle_table(recommendation),
                         "text": sle_section_text(recommendation, sle_points, worst_direction),
                         "figures": [{"id": "fig-sle", "svg": built["sle"], "caption": cap}]})
    # process damping (issue 19): on with its coefficient and source, or off (conservative)
    pd_cut = cut if cut is not None else (recommendation.cuts[0] if recommendation is not None
                                          and getattr(recommendation, "cuts", None) else None)
    if pd_cut is not None or lobes is not None:
        pd_lobes = lobes[0] if isinstance(lobes, (list, tuple)) and lobes else lobes
        pd_flags = _pd_check.describe_flags(pd_lobes, pd_cut) if pd_lobes is not None else ""
        sections.append({"id": "process-damping", "title": "Process damping",
                         "text": process_damping_statement(pd_cut, process_damping_source)
                         + (f" Per-speed check of the lobes: {pd_flags}." if pd_flags else ""),
                         "table": _pd_check.flagged_table(pd_lobes, pd_cut),
                         "figures": []})
    bullets = list(LIMITATIONS if limitations is None else limitations)
    if limitations is None and getattr(pd_cut, "process_damping", None):
        bullets[0] = LIMITATION_PROCESS_DAMPING_ON
    if bearing_loads is not None and len(bearing_loads):      # issue 22
        sections.append(bearing_loads_section(bearing_loads))
    if model_check:
        sections.append(model_check_section(model_check))
    for extra in extra_sections or ():
        sections.append(dict(extra))
    sections.append({"id": "limitations", "title": "Limitations of the model",
                     "bullets": bullets, "figures": []})
    for s in sections:
        s.setdefault("text", "")
        s.setdefault("table", None)
        s.setdefault("bullets", None)
        s.setdefault("pre", "")

    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    html = env.from_string(_TEMPLATE).render(title=title, generated=now, versions=versions,
                                             sections=sections, summary=summary)

    # ---- write: PDF to a temporary file first, then the HTML, then move both into place
    tmp_pdf = None
    try:
        if pdf_path is not None:
            tmp_pdf = _write_pdf_tmp(pdf_path, figs_for_pdf, title, recommendation, now)
        atomic_write_text(html_path, html)
        if tmp_pdf is not None:
            fileio.output_target(pdf_path)          # still a regular file (or absent)
            os.chmod(tmp_pdf, fileio.FILE_MODE & ~fileio._umask())
            os.replace(tmp_pdf, pdf_path)
            tmp_pdf = None
    except OSError as exc:
        raise InputError("output file", str(pdf_path or html_path),
                         f"a file that can be written ({exc.strerror or exc})") from None
    finally:
        if tmp_pdf is not None and os.path.exists(tmp_pdf):
            os.remove(tmp_pdf)
    n_fig = len(built) + len(sim_svgs)
    return ReportFiles(html=html_path, pdf=pdf_path, n_figures=n_fig,
                       sections=tuple(s["title"] for s in sections))


def bearing_loads_section(bearing_loads) -> dict:
    """The "Bearing loads in the cut" section: peak ball load and contact pressure of every
    bearing in the cut of each simulated recommendation, against the bearing's limit.

    Parameters
    ----------
    bearing_loads : pandas.DataFrame
        Rows of :func:`chatterkit.app.pipeline.bearing_loads_in_cut` (``rank``, ``rpm``,
        ``axial_depth``, ``bearing``, ``max_ball_load_n``, ``static_max_ball_load_n``,
        ``max_contact_pressure_pa``, ``contact_pressure_limit_pa``, ``pressure_ratio``,
        ``lift_off_steps``, ``chatter``).

    Returns
    -------
    dict
        A report section (id ``bearingloads``).
    """
    cols = ["rank", "rpm", "axial depth (mm)", "bearing", "peak ball load (N)",
            "static ball load (N)", "peak contact pressure (GPa)", "limit (GPa)", "peak / limit",
            "lift-off steps", "check"]
    rows = []
    over = 0
    for _, r in bearing_loads.iterrows():
        ratio = float(r["pressure_ratio"])
        bad = ratio > 1.0
        over += bad
        rows.append({"rank": int(r["rank"]), "rpm": format_rpm(r["rpm"]),
                     "axial depth (mm)": format_mm(r["axial_depth"]), "bearing": r["bearing"],
                     "peak ball load (N)": _fmt(r["max_ball_load_n"]),
                     "static ball load (N)": _fmt(r["static_max_ball_load_n"]),
                     "peak contact pressure (GPa)": _fmt(r["max_contact_pressure_pa"] / 1e9),
                     "limit (GPa)": _fmt(r["contact_pressure_limit_pa"] / 1e9),
                     "peak / limit": format_ratio(ratio),
                     "lift-off steps": int(r["lift_off_steps"]),
                     "check": ("OVER THE LIMIT" if bad else "ok")
                     + (", lift-off" if int(r["lift_off_steps"]) else "")
                     + (", chatter in the simulation" if bool(r["chatter"]) else "")})
    text = ("The cut of each of the top recommendations simulated on the spindle model with its "
            "nonlinear bearings (regenerative milling forces at the tool tip, Newmark time "
            "integration; stability.simulate_spindle): the largest ball load and Hertz contact "
            "pressure of every bearing during the cut, against the bearing's contact-pressure "
            "limit (ISO 76: 4.2 GPa unless the bearing states otherwise).")
    if over:
        text += f" {over} bearing row(s) exceed the limit: that operating point overloads the bearings."
    return {"id": "bearingloads", "title": "Bearing loads in the cut", "text": text,
            "table": {"columns": cols, "rows": rows, "text_columns": ("bearing", "check"),
                      "highlight_first": False},
            "figures": []}


def _write_pdf_tmp(pdf_path, figs, title, rec, now):
    from matplotlib.backends.backend_pdf import PdfPages

    from stability.report_plots import new_figure

    fd, tmp = tempfile.mkstemp(dir=pdf_path.parent, prefix=f".{pdf_path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        with PdfPages(tmp, metadata={"Title": title, "Creator": "chatterkit"}) as pp:
            fig, axes = new_figure(8.27, 11.0)
            ax = axes[0, 0]
            ax.axis("off")
            lines = [title, now, ""]
            if rec is not None:
                lines.append("rank   rpm   a_p (mm)  a_e (mm)  MRR (cm3/min)  P (kW)  reason")
                for r in rec.rows:
                    lines.append(f"{r['rank']:>4} {format_rpm(r['rpm']):>6} {format_mm(r['axial_depth']):>9} "
                                 f"{format_mm(r['radial_depth']):>9} {r['mrr_cm3_min']:>14.1f} "
                                 f"{r['power_w'] / 1e3:>7.2f}  {r['reason']}")
            ax.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", family="monospace", fontsize=8,
                    transform=ax.transAxes)
            pp.savefig(fig)
            for f in figs:
                pp.savefig(f)
        return tmp
    except BaseException:
        os.remove(tmp)
        raise


def model_check_section(rows) -> dict:
    """The report section of the tool-point model check (one row per recommendation).

    Parameters
    ----------
    rows : sequence of dict
        As :func:`chatterkit.app.pipeline.tool_point_model_check` returns them.

    Returns
    -------
    dict
        A report section (``id``, ``title``, ``text``, ``table``, ``figures``).
    """
    cols = ["rank", "rpm", "axial depth (mm)", "zero-order limit, modal model (mm)",
            "zero-order limit, full receptance (mm)", "modal / full", "check"]
    table_rows = []
    for r in rows:
        table_rows.append({"rank": r["rank"], "rpm": format_rpm(r["rpm"]),
                           "axial depth (mm)": format_mm(r["axial_depth"]),
                           "zero-order limit, modal model (mm)": format_mm(r["zoa_modal"]),
                           "zero-order limit, full receptance (mm)": format_mm(r["zoa_full"]),
                           "modal / full": _fmt(r["optimism"], 3),
                           "check": "OPTIMISTIC: treat the depth with caution" if r["flagged"] else "ok"})
    n_bad = sum(r["flagged"] for r in rows)
    kind = rows[0].get("model", "real") if rows else "real"
    if kind == "complex":
        text = ("The lobes run on a complex-mode model of the spindle model's tool point at each "
                "speed: the modes inside the FRF band, taken exactly from the linearised spindle "
                "with their full 2 x 2 residues (the gyroscopic cross terms included), as many as "
                "the band needs to match the full receptance (the modes above the band are left "
                "out, which errs on the conservative side). The time-domain check runs on the "
                "same modes, cross terms included. "
                "Both are compared here by the same zero-order method at each recommended speed; "
                "a ratio above 1 means the modal model, and so the lobe depth, is optimistic there. ")
    else:
        text = ("The lobes and the time-domain check run on a modal model fitted to the spindle "
                "model's tool-point receptance at each speed. It keeps the direct terms only, so the "
                "gyroscopic cross terms of the full 2 x 2 receptance, which grow with speed, and modes "
                "outside the fit band are left out. Both are compared here by the same zero-order "
                "method at each recommended speed; a ratio above 1 means the modal model, and so the "
                "lobe depth, is optimistic there. ")
    text += (f"{n_bad} of {len(rows)} recommendations are flagged (modal model more than 5 % "
             "optimistic): their depths may chatter." if n_bad else
             "No recommendation is flagged (within 5 %).")
    return {"id": "model-check", "title": "Tool-point model check",
            "text": text, "figures": [],
            "table": {"columns": cols, "rows": table_rows, "text_columns": {"check"},
                      "highlight_first": False}}
