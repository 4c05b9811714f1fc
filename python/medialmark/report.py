"""One self-contained HTML report of a landmark run (``medialmark landmark/evaluate --report``).

The page has no network dependency: every figure is an inline base64 PNG, the styles and the small
script that sorts and filters the shape table are inline. It shows

- the run: inputs, failed inputs, parameters, timings;
- every shape as a thumbnail with its numbered landmarks, in a table sortable by each column and
  filterable by flag and name; flagged shapes come first, and ``report.html#flagged`` opens with
  only those shown;
- the reference shape, the mean shape and the main modes at -2, 0, +2 sd with their share of
  the variance;
- for ``evaluate``, the compactness, generalisation and specificity curves of every model, with
  standard errors, and the Table 1 numbers.

Figures need matplotlib (``pip install 'medialmark[plot]'``).
"""

from __future__ import annotations

import base64
import datetime
import html
import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from medialmark.io import atomic_write, package_version
from medialmark.model import ShapeModel, unreflect
from medialmark.quality import Quality, _landmark_sets, assess, assess_landmarks, per_shape

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from medialmark._api import Landmarks
    from medialmark.evaluate import Table1
    from medialmark.plot import YAxis

__all__ = ["landmarks_report", "write_report"]

FloatArray = npt.NDArray[np.float64]

_MEASURES = (
    (
        "compactness",
        "Compactness C(M) / L",
        "cumulative variance per landmark\n(squared units, centroid size 1)",
    ),
    (
        "generalization",
        "Generalisation G(M)",
        "leave-one-out error, mean point distance\n(units of centroid size 1)",
    ),
    (
        "specificity",
        "Specificity S(M)",
        "distance of random model shapes to the\nnearest training shape (centroid size 1)",
    ),
)


def _png(fig: Figure, dpi: float = 100.0) -> str:
    """Encode the figure as a ``data:image/png;base64,...`` URI."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _figure(width: float, height: float) -> Figure:
    """Make a matplotlib Figure on its own Agg canvas (no pyplot state: nothing to close)."""
    from medialmark import plot

    plot._pyplot()  # the ImportError with the install hint when matplotlib is missing
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def _thumbnails(
    contours: Sequence[FloatArray],
    points: FloatArray,
    size_px: int,
    highlight: Sequence[bool],
    y_axis: YAxis = "down",
) -> list[str]:
    """Draw a small PNG per shape on one reused figure (a new figure each is 3x slower)."""
    import matplotlib as mpl

    from medialmark.plot import _label_step, _landmark_panel

    l_count = points.shape[1]
    colours = mpl.colormaps["viridis"](np.arange(l_count) / max(l_count - 1, 1))
    step = _label_step(l_count, most=8)
    dpi = 80.0
    fig = _figure(size_px / dpi, size_px / dpi)
    ax = fig.add_axes((0.02, 0.02, 0.96, 0.96))
    out = []
    for k, c in enumerate(contours):
        ax.cla()
        _landmark_panel(ax, c, points[k], colours, step, fontsize=5.5, size=5.0, y_axis=y_axis)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():
            spine.set_visible(bool(highlight[k]))
            spine.set_edgecolor("tab:red")
            spine.set_linewidth(2.0)
        out.append(_png(fig, dpi=dpi))
    return out


def _single(contour: FloatArray, points: FloatArray, title: str, y_axis: YAxis = "down") -> str:
    """Draw one shape larger, with every landmark numbered (or every k-th)."""
    import matplotlib as mpl

    from medialmark.plot import _label_step, _landmark_panel

    l_count = len(points)
    norm = mpl.colors.Normalize(vmin=0, vmax=max(l_count - 1, 1))
    colours = mpl.colormaps["viridis"](norm(np.arange(l_count)))
    fig = _figure(5.2, 4.6)
    ax = fig.add_axes((0.03, 0.03, 0.8, 0.88))
    _landmark_panel(
        ax, contour, points, colours, _label_step(l_count, most=30), size=14.0, y_axis=y_axis
    )
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)
    cax = fig.add_axes((0.87, 0.15, 0.03, 0.7))
    bar = fig.colorbar(mpl.cm.ScalarMappable(norm=norm, cmap="viridis"), cax=cax)
    bar.set_label("landmark index")
    return _png(fig)


def _modes(model: ShapeModel, n_modes: int = 3, y_axis: YAxis = "down") -> str:
    """Mean shape and the first modes at -2, 0, +2 sd, each titled with its share of variance."""
    from medialmark.plot import _set_y_axis

    rows = max(1, min(n_modes, model.n_modes))
    sig = (-2.0, 0.0, 2.0)
    fig = _figure(2.4 * len(sig), 2.4 * rows + 0.3)
    axes = fig.subplots(rows, len(sig), squeeze=False)
    ratio = model.explained_variance_ratio
    mean = np.vstack([model.mean, model.mean[:1]])
    shapes = [model.mode_shapes(r, sig) for r in range(rows)]
    stacked = np.concatenate([s.reshape(-1, 2) for s in shapes] + [mean])
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    for r in range(rows):
        for c, s in enumerate(sig):
            ax = axes[r, c]
            ax.plot(mean[:, 0], mean[:, 1], "-", color="0.82", lw=2.0)
            p = np.vstack([shapes[r][c], shapes[r][c][:1]])
            ax.plot(p[:, 0], p[:, 1], "-", color="tab:blue", lw=1.2)
            ax.plot(p[:1, 0], p[:1, 1], "o", ms=3, color="k")
            ax.set_xlim(lo[0] - pad, hi[0] + pad)
            ax.set_ylim(lo[1] - pad, hi[1] + pad)
            _set_y_axis(ax, y_axis)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            head = f"mode {r + 1} ({100 * ratio[r]:.1f} % of variance)"
            ax.set_title(head + ("\nmean" if s == 0 else f"\n{s:+g} sd"), fontsize=8)
    fig.tight_layout()
    return _png(fig)


def _curves(curves: Mapping[str, Mapping[str, tuple[Any, Any]]]) -> str:
    """Compactness, generalisation, specificity against M, one line per model, se as bars."""
    from medialmark.plot import _measure_lines

    fig = _figure(13.0, 4.0)
    axes = fig.subplots(1, 3)
    for ax, (key, title, unit) in zip(axes, _MEASURES):
        _measure_lines(ax, curves, key)
        ax.set_title(f"{title}: lower is better", fontsize=10)
        ax.set_xlabel("number of modes M")
        ax.set_ylabel(unit, fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return _png(fig)


def _fmt(x: Any) -> str:
    if isinstance(x, bool) or x is None:
        return "" if x is None else ("yes" if x else "no")
    if isinstance(x, (float, np.floating)):
        v = float(x)
        if not math.isfinite(v):
            return "–"
        return f"{v:.4g}"
    if isinstance(x, (dict, list, tuple)):
        return json.dumps(x, default=str)
    return str(x)


def _kv_table(rows: Mapping[str, Any], cls: str = "kv") -> str:
    body = "".join(
        f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(_fmt(v))}</td></tr>"
        for k, v in rows.items()
    )
    return f'<table class="{cls}">{body}</table>'


def _markdown_tables(text: str) -> str:
    """Turn the ``|``-tables and paragraphs of :meth:`Table1.to_markdown` into HTML."""
    out: list[str] = []
    table: list[list[str]] = []

    def flush() -> None:
        if not table:
            return
        head, *rest = table
        rest = [r for r in rest if not all(set(c) <= set("-:") for c in r)]
        out.append(
            '<table class="grid"><thead><tr>'
            + "".join(f"<th>{html.escape(c)}</th>" for c in head)
            + "</tr></thead><tbody>"
            + "".join(
                "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rest
            )
            + "</tbody></table>"
        )
        table.clear()

    for line in text.splitlines():
        s = line.strip()
        if s.startswith("|"):
            table.append([c.strip() for c in s.strip("|").split("|")])
            continue
        flush()
        if s.startswith("#"):
            out.append(f"<h3>{html.escape(s.lstrip('#').strip())}</h3>")
        elif s:
            out.append(f"<p>{html.escape(s)}</p>")
    flush()
    return "\n".join(out)


_CSS = """
body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:1600px}
h1{font-size:1.5em;margin-bottom:.2em} h2{margin-top:1.6em;border-bottom:1px solid #ccc}
nav a{margin-right:1em} .muted{color:#666}
table{border-collapse:collapse;font-size:.88em}
table.kv th{text-align:left;padding:2px 12px 2px 0;font-weight:600;vertical-align:top}
table.kv td{padding:2px 0}
table.grid th,table.grid td{border:1px solid #ccc;padding:3px 6px;text-align:right}
table.grid td:first-child,table.grid th:first-child{text-align:left}
table.grid.text td,table.grid.text th{text-align:left}
#shapes-table th{cursor:pointer;background:#f3f3f3;position:sticky;top:0;user-select:none}
#shapes-table th.asc::after{content:" ▲"} #shapes-table th.desc::after{content:" ▼"}
#shapes-table td,#shapes-table th{border:1px solid #ddd;padding:2px 6px;text-align:right}
#shapes-table td.l{text-align:left}
#shapes-table tr.flagged td{background:#fdecec} #shapes-table tr.ref td{background:#eaf1fb}
#shapes-table img{display:block}
.reason{display:inline-block;background:#c62828;color:#fff;border-radius:3px;padding:0 4px;
margin:1px;font-size:.85em}
.controls{margin:.6em 0;padding:.5em;background:#f7f7f7;border:1px solid #ddd}
.controls label{margin-right:1.2em} .bad{color:#c62828;font-weight:600}
figure{margin:.5em 0} figcaption{font-size:.85em;color:#555;max-width:70em}
"""

_JS = """
(function () {
  var table = document.getElementById("shapes-table");
  var body = table.tBodies[0];
  var rows = Array.prototype.slice.call(body.rows);
  var only = document.getElementById("flagged-only");
  var kind = document.getElementById("flag-kind");
  var text = document.getElementById("name-filter");
  var count = document.getElementById("shown-count");
  function apply() {
    var q = text.value.toLowerCase(), k = kind.value, shown = 0;
    rows.forEach(function (r) {
      var ok = (!only.checked || r.dataset.flagged === "1")
        && (k === "" || (" " + r.dataset.flags + " ").indexOf(" " + k + " ") >= 0)
        && (q === "" || r.dataset.name.toLowerCase().indexOf(q) >= 0);
      r.hidden = !ok;
      if (ok) { shown += 1; }
    });
    count.textContent = shown + " of " + rows.length + " shapes shown";
  }
  function sortBy(th, col) {
    var desc = !th.classList.contains("desc");
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (c) {
      c.classList.remove("asc", "desc");
    });
    th.classList.add(desc ? "desc" : "asc");
    var num = th.dataset.type === "num";
    rows.sort(function (a, b) {
      var x = a.cells[col].dataset.v, y = b.cells[col].dataset.v;
      var d = num ? (parseFloat(x) - parseFloat(y)) : x.localeCompare(y);
      if (isNaN(d)) { d = isNaN(parseFloat(x)) ? (isNaN(parseFloat(y)) ? 0 : 1) : -1; }
      else if (desc) { d = -d; }
      return d || (parseInt(a.dataset.index, 10) - parseInt(b.dataset.index, 10));
    });
    rows.forEach(function (r) { body.appendChild(r); });
  }
  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, col) {
    if (th.dataset.type) { th.addEventListener("click", function () { sortBy(th, col); }); }
  });
  [only, kind].forEach(function (el) { el.addEventListener("change", apply); });
  text.addEventListener("input", apply);
  if (window.location.hash === "#flagged") { only.checked = true; }
  apply();
  document.body.dataset.ready = "1";
})();
"""


def _shape_rows(
    names: Sequence[str],
    thumbs: Sequence[str],
    quality: Quality,
    transfer_costs: FloatArray | None,
    reference: int | None,
) -> str:
    order = quality.flagged_indices + [k for k in range(quality.n_shapes) if not quality.flagged[k]]
    kinds = quality.flag_kinds
    out = []
    for k in order:
        flags = [name for name, f in kinds.items() if f[k]]
        reasons = "".join(
            f'<span class="reason">{html.escape(r)}</span>' for r in quality.reasons(k)
        )
        if k == reference:
            reasons += " <b>reference</b>"
        cost = float(transfer_costs[k]) if transfer_costs is not None else float("nan")
        z = float(quality.cost_score[k])
        ratios = quality.energy_ratio
        fit = float(ratios[k]) if ratios is not None else float("nan")
        cls = "flagged" if quality.flagged[k] else ("ref" if k == reference else "")

        def num(v: float, shown: str) -> str:
            key = "NaN" if not math.isfinite(v) else repr(v)
            return f'<td data-v="{key}">{shown}</td>'

        out.append(
            f'<tr class="{cls}" data-index="{k}" data-flagged="{int(quality.flagged[k])}" '
            f'data-flags="{" ".join(flags)}" data-name="{html.escape(names[k])}">'
            + num(float(k), str(k))
            + f'<td data-v="{len(flags)}"><img src="{thumbs[k]}" alt="shape {k}" '
            f'loading="lazy"></td>'
            + f'<td class="l" data-v="{html.escape(names[k])}">{html.escape(names[k])}</td>'
            + num(float(len(flags)), str(len(flags)))
            + f'<td class="l" data-v="{html.escape(" ".join(quality.reasons(k)))}">{reasons}</td>'
            + num(float(quality.max_gap[k]), f"{quality.max_gap[k]:.1f}")
            + num(float(quality.order_breaks[k]), str(int(quality.order_breaks[k])))
            + num(z, "–" if not math.isfinite(z) else f"{z:.1f}")
            + num(cost, "–" if not math.isfinite(cost) else f"{cost:.4g}")
            + num(fit, "–" if not math.isfinite(fit) else f"{fit:.2f}")
            + num(float(quality.fallback[k]), "yes" if quality.fallback[k] else "")
            + "</tr>"
        )
    return "\n".join(out)


def write_report(
    path: str | Path,
    *,
    contours: Sequence[npt.ArrayLike],
    points: npt.ArrayLike,
    names: Sequence[str],
    quality: Quality | None = None,
    reference: int | None = None,
    transfer_costs: npt.ArrayLike | None = None,
    reflected: npt.ArrayLike | None = None,
    model: ShapeModel | None = None,
    table: Table1 | None = None,
    inputs: Mapping[str, Any] | None = None,
    failed: Sequence[tuple[str, str]] = (),
    parameters: Mapping[str, Any] | None = None,
    timings: Mapping[str, float] | None = None,
    title: str = "medialmark report",
    thumbnail_px: int = 170,
    y_axis: YAxis = "down",
) -> Path:
    """Write one self-contained HTML report of a landmark result and return its path.

    Parameters
    ----------
    path
        The ``.html`` file to write (atomically).
    contours
        S dense closed contours (``Shape.contour``).
    points
        (S, L, 2) corresponding landmarks.
    names
        A name per shape (its file name).
    quality
        The flags (:func:`medialmark.quality.assess`); computed from the contours, the points
        and ``reference`` when None.
    reference
        Index of the reference shape.
    transfer_costs
        (S,) reference-to-shape costs, shown in the table when given.
    reflected
        (S,) bool: the shapes matched as mirror images (``Landmarks.reflected``), for the flags
        computed here when ``quality`` is None (``quality.reflected`` otherwise).
    model
        The shape model whose mean and modes are drawn (default: fitted to ``points``, mirror
        images mirrored back, :func:`~medialmark.model.unreflect`).
    table
        A :class:`~medialmark.evaluate.Table1` (``evaluate``): its curves and numbers are shown.
    inputs
        What went in (``{"inputs": ..., "files": ...}``), shown in the run summary.
    failed
        ``(source, message)`` of the inputs left out.
    parameters
        The run's parameters.
    timings
        Seconds per stage.
    title
        The page title.
    thumbnail_px
        Side of each thumbnail in pixels.
    y_axis
        Which way the y axis of the shape drawings points: ``"down"`` (image coordinates:
        masks, ``.pts`` files) or ``"up"`` (outline and TPS files digitised with y up, as
        Momocs and tpsDig store them). The run table says which.

    Returns
    -------
    The path written.

    Raises
    ------
    ImportError
        Without matplotlib.
    ValueError
        For a ``y_axis`` other than ``"down"`` or ``"up"``.
    """
    from medialmark.plot import _check_y_axis

    _check_y_axis(y_axis)
    pts = _landmark_sets(points)
    cons = [np.asarray(c, dtype=np.float64) for c in contours]
    s_count, l_count = pts.shape[:2]
    if len(cons) != s_count or len(names) != s_count:
        raise ValueError(f"{len(cons)} contours and {len(names)} names for {s_count} shapes")
    costs = None if transfer_costs is None else np.asarray(transfer_costs, dtype=np.float64)
    if quality is None:
        quality = assess(cons, pts, transfer_costs=costs, reference=reference, reflected=reflected)
    if model is None:
        # Mirror images (reflection=True) are mirrored back, or the model's first mode is the
        # mirror.
        model = ShapeModel.fit(unreflect(pts, quality.reflected))
    thumbs = _thumbnails(cons, pts, thumbnail_px, quality.flagged.tolist(), y_axis)
    n_flagged = int(np.sum(quality.flagged))

    run: dict[str, Any] = {
        "medialmark": package_version(),
        "written": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "shapes landmarked": s_count,
        "landmarks per shape": l_count,
        "reference": "–" if reference is None else f"{reference}: {names[reference]}",
        "inputs left out": len(failed),
        "shapes flagged": n_flagged,
        "figures' y axis": y_axis,
    }
    run.update(dict(inputs or {}))
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        '<nav><a href="#run">run</a><a href="#shapes">shapes</a>'
        '<a href="#reference">reference</a><a href="#model">mean and modes</a>'
        + ('<a href="#measures">measures</a>' if table is not None else "")
        + "</nav>",
        '<section id="run"><h2>Run</h2>',
        _kv_table(run),
    ]
    if failed:
        parts.append(
            f'<h3 class="bad">{len(failed)} input(s) left out</h3><table class="grid text">'
            "<tr><th>input</th><th>why</th></tr>"
        )
        parts += [f"<tr><td>{html.escape(s)}</td><td>{html.escape(m)}</td></tr>" for s, m in failed]
        parts.append("</table>")
    if parameters:
        parts += ["<h3>Parameters</h3>", _kv_table(parameters)]
    if timings:
        parts += [
            "<h3>Timings</h3>",
            _kv_table({k: f"{v:.2f} s" for k, v in timings.items()}),
        ]
    th = quality.thresholds
    parts += [
        "</section>",
        '<section id="shapes"><h2>Shapes</h2>',
        f'<p><span class="{"bad" if n_flagged else ""}">{n_flagged} of {s_count} shapes '
        "flagged</span>, listed first (worst first). A shape is flagged when the reference's "
        "match to it fell back to the whole contour, when its largest gap between consecutive "
        f"landmarks exceeds {th['gap_ratio']:g}× the reference's largest gap "
        f"({quality.gap_baseline:.1f} %) and {th['min_gap']:g} % of the perimeter, when its "
        "landmarks leave the contour order, or when its transfer cost is a robust outlier "
        f"(z &gt; {th['cost_z']:g} and over {th['min_cost_ratio']:g}× the median), when the "
        "elastic energy of its match is such an outlier (z &gt; "
        f"{th.get('energy_z', float('nan')):g} and over "
        f"{th.get('min_energy_ratio', float('nan')):g}× the median: its outline does not "
        "register with the reference's as the others do), when it was turned more than "
        f"{th['pose_offset']:g}° against a group whose rotations agree, "
        f"when its pose is unsure (another pose fits within {th['pose_margin_min']:g}×, "
        "unless an agreeing group confirms it), or when it looks like a mirror image of the "
        "reference (its mirror image fits more than "
        f"{1.0 / th.get('mirror_margin_min', float('nan')):g}× better: landmark with "
        "reflection=True if the group mixes left and right). "
        "Click a column to sort; open this page as "
        "<code>report.html#flagged</code> to start with the flagged shapes only.</p>",
        *(f'<p class="bad">{html.escape(hint)}</p>' for hint in quality.advice),
        '<div class="controls">'
        f'<label><input type="checkbox" id="flagged-only"> flagged only ({n_flagged})</label>'
        '<label>flag <select id="flag-kind"><option value="">any</option>'
        '<option value="fallback">fallback</option><option value="gap">gap</option>'
        '<option value="order">order break</option><option value="cost">cost outlier</option>'
        '<option value="fit">fit outlier</option>'
        '<option value="turned">turned against the group</option>'
        '<option value="unsure">unsure pose</option>'
        '<option value="mirror">mirror image</option>'
        "</select></label>"
        '<label>name <input type="search" id="name-filter" placeholder="filter by name">'
        '</label><span id="shown-count" class="muted"></span></div>',
        '<table id="shapes-table"><thead><tr>'
        '<th data-type="num">#</th><th data-type="num">shape</th><th data-type="str">name</th>'
        '<th data-type="num">flags</th><th data-type="str">reasons</th>'
        '<th data-type="num">largest gap (% of perimeter)</th>'
        '<th data-type="num">order breaks</th><th data-type="num">cost z</th>'
        '<th data-type="num">transfer cost (χ² per pair)</th>'
        '<th data-type="num">energy (× median)</th>'
        '<th data-type="num">fallback</th></tr></thead><tbody>',
        _shape_rows(names, thumbs, quality, costs, reference),
        "</tbody></table></section>",
    ]
    if reference is not None:
        ref_png = _single(cons[reference], pts[reference], f"reference: {names[reference]}", y_axis)
        parts += [
            '<section id="reference"><h2>Reference</h2><figure>',
            f'<img src="{ref_png}" alt="the reference shape">',
            "<figcaption>The reference shape, whose samples became the landmarks, numbered in "
            "contour order (the ring marks landmark 0).</figcaption></figure></section>",
        ]
    ratio = model.explained_variance_ratio
    modes_rows = {
        f"mode {m + 1}": f"{100 * ratio[m]:.1f} % of the variance "
        f"(cumulative {100 * float(np.sum(ratio[: m + 1])):.1f} %)"
        for m in range(min(model.n_modes, 5))
    }
    parts += ['<section id="model"><h2>Mean shape and modes</h2>']
    if model.n_modes:
        parts += [
            f'<figure><img src="{_modes(model, y_axis=y_axis)}" alt="mean shape and modes">',
            "<figcaption>The mean shape (grey, in every panel) and each mode at −2, 0 and +2 "
            "standard deviations (blue; the dot is landmark 0), in the Procrustes frame "
            f"({model.n_shapes} shapes, {model.n_landmarks} landmarks).</figcaption></figure>",
            _kv_table(modes_rows),
        ]
    else:
        parts.append("<p>The model has no modes (the shapes do not vary).</p>")
    parts.append("</section>")
    if table is not None:
        parts += [
            '<section id="measures"><h2>Model measures</h2><figure>',
            f'<img src="{_curves(table.curves())}" alt="compactness, generalisation, specificity">',
            "<figcaption>Compactness (per landmark), generalisation and specificity against "
            "the number of modes M, mean ± standard error; lower is better for all three. "
            f"Units: {html.escape(table.units)}.</figcaption></figure>",
            _markdown_tables(table.to_markdown()),
            "</section>",
        ]
    parts += [f"<script>{_JS}</script>", "</body></html>", ""]
    out = Path(path)
    atomic_write(out, "\n".join(parts))
    return out


def landmarks_report(
    lm: Landmarks,
    path: str | Path,
    *,
    points: npt.ArrayLike | None = None,
    **kwargs: Any,
) -> Path:
    """:func:`write_report` of a :class:`~medialmark.Landmarks` result.

    Parameters
    ----------
    lm
        The landmarks (:func:`medialmark.landmark`).
    path
        The ``.html`` file to write.
    points
        Landmarks to show instead of ``lm.points`` (e.g. slid ones); the flags are measured
        on them.
    **kwargs
        Passed on to :func:`write_report` (``parameters``, ``timings``, ``inputs``, ...).

    Returns
    -------
    The path written.
    """
    pts = np.asarray(lm.points if points is None else points, dtype=np.float64)
    costs = kwargs.pop("transfer_costs", per_shape(lm, "transfer_costs"))
    contours = [s.contour for s in lm.shapes]
    quality = kwargs.pop("quality", None)
    if quality is None:
        quality = assess_landmarks(lm, pts)
    kwargs.setdefault("names", [Path(s).name for s in lm.sources])
    kwargs.setdefault("failed", lm.failed)
    return write_report(
        path,
        contours=contours,
        points=pts,
        quality=quality,
        reference=lm.reference,
        transfer_costs=costs,
        **kwargs,
    )
