"""adrcert.report: the certification report of one scenario, one self-contained HTML file
(docs/report.md). Every number in it is taken from the results of `certify`, `bandwidth`,
`crosscheck` and `simulate` (the dicts of the CLI's --json, docs/json.md); the report
computes none of its own. Figures are drawn by matplotlib as SVG and placed inline; the page
has no scripts and loads nothing."""
from __future__ import annotations

import hashlib
import html
import io
import json
import math
import os
import re
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Iterable, Optional, Sequence

from . import _core

# The sections of every report, in order: (id, heading). A test checks each is present.
SECTIONS = (
    ("scenario", "Scenario"),
    ("verdict", "Verdict"),
    ("omega-sets", "Observer bandwidths ω"),
    ("lag-sets", "Actuator lags T"),
    ("certificate", "Certificate"),
    ("robust", "Uncertain plant (robust sets)"),
    ("sampled", "Sampled loop"),
    ("poles", "Pole map"),
    ("bounds", "Tracking error bounds against a simulation"),
    ("assumptions", "Assumptions and warnings"),
    ("results", "Complete results"),
)

_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;margin:0 auto;
max-width:60rem;padding:1.5rem;color:#1b1b1b;line-height:1.45}
h1{font-size:1.6rem;margin-bottom:.2rem}h2{border-bottom:2px solid #ccd;padding-bottom:.2rem;
margin-top:2rem}h3{margin-bottom:.3rem}
table{border-collapse:collapse;margin:.5rem 0}td,th{border:1px solid #ccd;padding:.2rem .5rem;
text-align:left;vertical-align:top}th{background:#f0f2f7}
td.num{font-family:ui-monospace,monospace;text-align:right}
table.matrix td{font-family:ui-monospace,monospace;text-align:right;font-size:.85rem}
pre{background:#f6f7f9;padding:.6rem;overflow-x:auto;font-size:.8rem}
.ok{color:#0a6b2a;font-weight:600}.bad{color:#a31515;font-weight:600}
.undecided{color:#8a5a00;font-weight:600}.muted{color:#666}
figure{margin:1rem 0}figcaption{color:#444;font-size:.9rem}
figure svg{max-width:100%;height:auto}
"""


_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def _esc(text: str) -> str:
    """Text for the page: control bytes shown as \\xNN (an ESC in a scenario's name must
    not reach a terminal that later shows the file), then the HTML specials."""
    return html.escape(_CONTROL.sub(lambda m: "\\x%02x" % ord(m.group()), str(text)))


def _fmt(x: Any, digits: int = 10) -> str:
    """A number as the report prints it: %g with `digits` significant digits."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "—"
        return "%.*g" % (digits, x)
    return _esc(str(x))


def _intervals(iv: Optional[Sequence[Sequence[Optional[float]]]], unit: str = "") -> str:
    if not iv:
        return "none"
    parts = []
    for lo, hi in iv:
        left = "(0" if lo == 0 else "[" + _fmt(lo)
        right = "∞)" if hi is None else _fmt(hi) + "]"
        parts.append(left + ", " + right)
    return " ∪ ".join(parts) + (" " + unit if unit else "")


def _verdict(v: Any) -> str:
    """A verdict or status, coloured: proved good, proved or found bad, or undecided."""
    if v is True:
        v = "stable"
    elif v is False:
        v = "unstable"
    text = _esc(str(v).replace("_", " ")) if v is not None else "undecided"
    if v in ("stable", "certified", "found", "stable_throughout_range", "sound"):
        return '<span class="ok">%s</span>' % text
    # A search that found nothing has not refuted anything.
    if v is None or v in ("undecided", "not computed", "not_checked", "not_applicable",
                          "not_found", "time_limit"):
        return '<span class="undecided">%s</span>' % text
    return '<span class="bad">%s</span>' % text


def _rows(pairs: Iterable[tuple[str, Any]]) -> str:
    out = ["<table>"]
    for k, v in pairs:
        out.append("<tr><th>%s</th><td>%s</td></tr>" % (k, v))
    out.append("</table>")
    return "".join(out)


def _matrix(m: Any, digits: int = 6, max_size: int = 12) -> str:
    """A matrix as a table (at most max_size columns; larger ones as text in <details>)."""
    if m is None:
        return "—"
    rows = [list(map(float, r)) for r in m]
    if not rows:
        return "—"
    if len(rows[0]) > max_size:
        text = "\n".join(" ".join("%.*g" % (digits, x) for x in r) for r in rows)
        return ("<details><summary>%d × %d matrix</summary><pre>%s</pre></details>"
                % (len(rows), len(rows[0]), _esc(text)))
    body = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % _fmt(x, digits) for x in r)
                   for r in rows)
    return '<table class="matrix">%s</table>' % body


def _interval_flags(name: str, d: Optional[dict[str, Any]], key: str = "omega_intervals",
                    unit: str = "rad/s") -> list[tuple[str, Any]]:
    """A set's row: its intervals and how each was proved (docs/json.md "An interval set")."""
    if d is None:
        return [(name, '<span class="undecided">not computed</span>')]
    proofs = []
    for i, _ in enumerate(d.get(key) or []):
        ends = d["ends_verified"][i] if i < len(d.get("ends_verified", [])) else None
        inner = d["interior_proved"][i] if i < len(d.get("interior_proved", [])) else None
        how = d["interior_proof"][i] if i < len(d.get("interior_proof", [])) else None
        proofs.append("interval %d: end %s, interior %s%s" % (
            i + 1, "bracketed (a point proved outside lies just beyond)" if ends
            else "not bracketed", "proved" if inner else "not proved",
            " (" + _esc(str(how)) + ")" if how else ""))
    text = _intervals(d.get(key), unit)
    if d.get("undecided"):
        text += ' <span class="undecided">(%d scan pieces undecided)</span>' % d["undecided"]
    if proofs:
        text += '<br><span class="muted">%s</span>' % "; ".join(proofs)
    return [(name, text)]


# matplotlib is not thread-safe (its mathtext parser is shared): one report draws at a time.
_DRAWING = threading.Lock()


class _Figures:
    """matplotlib figures as inline SVG (no pyplot, no display)."""

    def __init__(self) -> None:
        import matplotlib
        from matplotlib.backends.backend_svg import FigureCanvasSVG
        from matplotlib.figure import Figure

        self._matplotlib = matplotlib
        self._figure = Figure
        self._canvas = FigureCanvasSVG
        self._count = 0

    def new(self, width: float = 7.5, height: float = 3.0, left: float = 1.9,
            bottom: float = 0.55, top: float = 0.3, hspace: float = 0.3) -> Any:
        """A figure of width x height inches with fixed margins (inches): a layout engine
        would measure every label first and double the drawing time."""
        fig = self._figure(figsize=(width, height))
        fig.subplots_adjust(left=left / width, right=1 - 0.2 / width, bottom=bottom / height,
                            top=1 - top / height, hspace=hspace)
        self._canvas(fig)
        return fig

    def plain_ticks(self, axis: Any) -> None:
        """Tick labels as %g text (no mathtext, which is slow to lay out) and no minor ticks
        (each tick is a handful of artists)."""
        from matplotlib.ticker import FuncFormatter, NullLocator

        axis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v))
        axis.set_minor_locator(NullLocator())

    def svg(self, fig: Any) -> str:
        self._count += 1
        buf = io.StringIO()
        # Text stays text; ids are salted per figure, so that several SVGs in one page never
        # share an id; no date, so that the same results give the same file.
        with self._matplotlib.rc_context({"svg.fonttype": "none",
                                          "svg.hashsalt": "adrcert-fig-%d" % self._count}):
            fig.savefig(buf, format="svg", metadata={"Date": None})
        text = buf.getvalue()
        return text[text.index("<svg"):]


def _set_bars(figs: _Figures, ax: Any,
              rows: list[tuple[str, Optional[dict[str, Any]], str]],
              lo_limit: float, hi_limit: float) -> None:
    """Horizontal bars of interval sets (an interval set's dict and the key of its
    intervals) on a log axis: solid over the proved part [interior_proved_from, hi] of each
    interval, hatched over the rest."""

    def bar(y: int, a: float, b: float, proved: bool) -> None:
        a, b = max(a, lo_limit), min(b, hi_limit)
        if b > a:
            ax.barh(y, b - a, left=a, height=0.6, color="#3b7dd8" if proved else "#f0c060",
                    hatch=None if proved else "//", edgecolor="#1d3f6e")

    for y, (_, d, key) in enumerate(rows):
        d = d or {}
        proved_from = d.get("interior_proved_from") or []
        for i, (lo, hi) in enumerate(d.get(key) or []):
            a = lo if lo else lo_limit
            b = hi if hi is not None else hi_limit
            start = proved_from[i] if i < len(proved_from) else None
            if start is None:
                bar(y, a, b, False)
            else:
                bar(y, a, max(a, start), False)
                bar(y, max(a, start), b, True)
    ax.set_yticks(range(len(rows)), [r[0] for r in rows])
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlim(lo_limit, hi_limit)
    figs.plain_ticks(ax.xaxis)
    ax.grid(axis="x", which="major", color="#ddd")


def _omega_limits(values: Iterable[Optional[float]], mark: float) -> tuple[float, float]:
    finite = [v for v in values if v is not None and v > 0 and math.isfinite(v)] + [mark]
    return min(finite) / 10.0, max(finite) * 10.0


def _collect_ends(sets: Iterable[Optional[list[Any]]]) -> list[Optional[float]]:
    out: list[Optional[float]] = []
    for iv in sets:
        for lo, hi in iv or []:
            out += [lo, hi]
    return out


def _scenario_source(scenario: _core.Scenario) -> tuple[str, str, str]:
    """(what the scenario is, its text, its SHA-256): a file's bytes, or the canonical JSON
    of a dict or of the built-in default's echo."""
    if isinstance(scenario, (str, os.PathLike)):
        path = os.fspath(scenario)
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError as e:
            raise ValueError("%s: cannot read the scenario file (%s)" % (path, e.strerror)) from None
        return ("file " + path, data.decode("utf-8", "replace"),
                hashlib.sha256(data).hexdigest() + " (of the file's bytes)")
    if scenario is None:
        echo = _plain(_core.scenario(None))
        text = json.dumps(echo, indent=2, sort_keys=True)
        canon = json.dumps(echo, sort_keys=True, separators=(",", ":"))
        return ("the built-in default scenario", text,
                hashlib.sha256(canon.encode()).hexdigest() + " (of its echo as canonical JSON)")
    plain = _plain(scenario)
    text = json.dumps(plain, indent=2, sort_keys=True)
    canon = json.dumps(plain, sort_keys=True, separators=(",", ":"))
    return ("a scenario dict", text,
            hashlib.sha256(canon.encode()).hexdigest() + " (of the dict as canonical JSON)")


def _plain(x: Any) -> Any:
    """A result as JSON has it: numpy arrays as lists, NaN as null."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    tolist = getattr(x, "tolist", None)
    if tolist is not None:
        return _plain(tolist())
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _json_text(x: Any) -> str:
    return json.dumps(_plain(x), indent=1, allow_nan=False)


def _run(max_seconds: Optional[float], scenario: _core.Scenario) -> tuple[dict[str, Any], list[str]]:
    """The four calls, two at a time (they release the GIL), and the warnings they issued."""
    calls: dict[str, Callable[[], Any]] = {
        "certify": lambda: _core.certify(scenario, max_seconds=max_seconds),
        "crosscheck": lambda: _core.crosscheck(scenario, max_seconds=max_seconds),
        "simulate": lambda: _core.simulate(scenario, record=True, max_seconds=max_seconds),
        "bandwidth": lambda: _core.bandwidth(scenario, max_seconds=max_seconds),
    }
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with ThreadPoolExecutor(max_workers=max(1, min(4, os.cpu_count() or 1))) as pool:
            futures = {k: pool.submit(f) for k, f in calls.items()}
            results = {k: f.result() for k, f in futures.items()}
    seen: list[str] = []
    for w in caught:
        text = str(w.message)
        if text not in seen:
            seen.append(text)
    return results, seen


def report(scenario: _core.Scenario = None, path: Optional[str | os.PathLike[str]] = None,
           max_seconds: Optional[float] = None) -> str:
    """The certification report of `scenario` (a dict, a path, or None for the built-in
    default) as one self-contained HTML page; written to `path` when given. It runs
    certify, bandwidth, crosscheck and simulate(record=True) (with `max_seconds` each) and
    shows their results: the exact and certified ω and T sets with the scenario's ω and T
    marked, the certificate and how it was verified, the robust and sampled sets, the pole
    map, e1(t) against the bounds, and the assumptions and warnings. Bad input raises
    ValueError as the commands do."""
    _core.scenario(scenario)  # validates before any work (ValueError with the CLI's message)
    if path is not None and isinstance(scenario, (str, os.PathLike)) and os.path.exists(path) \
            and os.path.samefile(path, scenario):
        raise ValueError("path = %s: the scenario file itself: expected another path"
                         % _CONTROL.sub("?", os.fspath(path)))
    source, text, digest = _scenario_source(scenario)
    results, caught = _run(max_seconds, scenario)
    with _DRAWING:
        page = _render(source, text, digest, results, caught)
    if path is not None:
        _write_whole(os.fspath(path), page)
    return page


def _write_whole(path: str, text: str) -> None:
    """Writes `text` to a temporary file beside `path` and renames it into place: a failed
    write never leaves a truncated report that looks complete."""
    import tempfile

    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".partial.", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _render(source: str, text: str, digest: str, r: dict[str, Any], caught: list[str]) -> str:
    # As JSON has them (lists, NaN as None); simulate's recorded series stay arrays.
    c, b, x = (_plain(r[k]) for k in ("certify", "bandwidth", "crosscheck"))
    s = r["simulate"]
    r = {"certify": c, "bandwidth": b, "crosscheck": x, "simulate": s}
    sc = c["scenario"]
    figs = _Figures()
    omega = float(sc["omega"])
    body: dict[str, str] = {}

    # --- scenario
    body["scenario"] = _rows([
        ("source", _esc(source)),
        ("SHA-256", "<code>%s</code>" % _esc(digest)),
        ("adrcert version", _esc(_core.__version__)),
        ("axes n", _fmt(sc["n"])),
        ("B (plant)", _matrix(sc["B"])),
        ("B_model (in the law)", _matrix(sc["B_model"])),
        ("lags T [s]", ", ".join(_fmt(t) for t in sc["T"])),
        ("ω [rad/s], κ", "%s, %s" % (_fmt(omega), _fmt(sc["kappa"]))),
        ("observer K̄1..K̄3 (scaled)", _matrix(sc["observer"])),
        ("controller K̄p, K̄d (scaled)", _matrix(sc["controller"])),
        ("disturbance compensation w_c", _fmt(sc["w_c"])),
    ]) + "<details><summary>the scenario as given</summary><pre>%s</pre></details>" % (
        _esc(text)) + ("<details><summary>the scenario as understood (its echo)"
                              "</summary><pre>%s</pre></details>" % _esc(_json_text(sc)))

    # --- verdict
    ex, opt, pap = c.get("exact"), c.get("optimized_certificate"), c.get("paper_certificate")
    rob = c.get("robust") or {}
    samp = c.get("sampled")
    verdict_rows = [
        ("closed loop at the scenario's gains (exact, proved)",
         _verdict(ex["verdict"]) if ex else _verdict("not computed")),
        ("optimized certificate (block-diagonal V)",
         _verdict(opt["status"]) if opt else _verdict("not computed")),
        ("paper's certificate (Q̄c = Q̄o = I)", _verdict(pap["status"]) if pap else "—"),
    ]
    if rob.get("exact") is not None:
        verdict_rows.append(("every fixed plant of the box (robust exact)",
                             _verdict(rob["exact"].get("stable"))))
    if rob.get("certified") is not None:
        verdict_rows.append(("one V for the whole box (robust certified)",
                             _verdict(rob["certified"].get("status"))))
    if samp is not None:
        verdict_rows.append(("sampled loop at h = %s s" % _fmt(samp.get("sample_period")),
                             _verdict(samp.get("verdict"))))
    if c.get("termination") != "complete":
        verdict_rows.append(("run", '<span class="undecided">%s: not computed %s</span>' % (
            _esc(str(c.get("termination"))), _esc(", ".join(c["not_computed"])))))
    body["verdict"] = _rows(verdict_rows)

    # --- omega sets
    rb = b.get("robust") or {}
    sets = [
        ("exact", b.get("exact")),
        ("paper certificate", b.get("paper_certificate")),
        ("optimized certificate", b.get("optimized_certificate")),
        ("robust exact", rb.get("exact")),
        ("robust certified", rb.get("certified")),
        ("parameter-dependent V", rb.get("parameter_dependent")),
        ("sampled (h = %s s)" % _fmt((b.get("sampled") or {}).get("sample_period")),
         b.get("sampled")),
        ("sampled robust exact",
         (((b.get("sampled") or {}).get("robust") or {}).get("exact"))),
        ("sampled robust certified",
         (((b.get("sampled") or {}).get("robust") or {}).get("certified"))),
    ]
    sets = [(k, v) for k, v in sets if v is not None and (k != "parameter-dependent V"
                                                         or v.get("applicable"))
            and (not k.startswith("sampled robust") or v.get("omega_intervals") is not None)]
    if "sampled" not in b:
        sets = [(k, v) for k, v in sets if not k.startswith("sampled")]
    lo, hi = _omega_limits(_collect_ends(v.get("omega_intervals") for _, v in sets), omega)
    lo = max(lo, b["omega_range"][0])
    hi = min(hi, b["omega_range"][1])
    fig = figs.new(7.5, 0.45 * len(sets) + 1.2)
    ax = fig.add_subplot()
    _set_bars(figs, ax, [(k, v, "omega_intervals") for k, v in sets], lo, hi)
    ax.axvline(omega, color="#a31515", lw=1.5)
    ax.annotate("scenario ω = %.4g" % omega, (omega, -0.5), color="#a31515", fontsize=8,
                xytext=(3, 0), textcoords="offset points", va="bottom")
    ax.set_xlabel("observer bandwidth ω [rad/s] at κ = %.4g" % b["kappa"])
    rows: list[tuple[str, Any]] = []
    for k, v in sets:
        rows += _interval_flags(k, v)
    body["omega-sets"] = (
        "<figure>%s<figcaption>The ω sets of <code>bandwidth</code>, searched in [%s, %s] rad/s: "
        "solid where every point is proved, hatched where not (found by a search or a scan); the "
        "red line is "
        "the scenario's ω.</figcaption></figure>" % (
            figs.svg(fig), _fmt(b["omega_range"][0]), _fmt(b["omega_range"][1]))
        + _rows(rows))

    # --- lag sets
    if ex:
        tiv = ex.get("T_intervals")
        tmax = max(float(t) for t in sc["T"])
        ends = [e for e in _collect_ends([tiv]) if e] + [tmax]
        fig = figs.new(7.5, 1.6)
        ax = fig.add_subplot()
        _set_bars(figs, ax, [("exact", dict(ex["T_intervals_flags"], T_intervals=tiv),
                              "T_intervals")],
                  min(ends) / 100.0, max(ends) * 10.0)
        ax.axvline(tmax, color="#a31515", lw=1.5)
        ax.set_xlabel("largest lag max_i T_i [s] (every lag scaled together)")
        t_rows = _interval_flags("stable lags (exact)", ex.get("T_intervals_flags", {}) | {
            "omega_intervals": tiv}, unit="s")
        t_rows.append(("T_max (end of the interval holding the scenario's T)",
                       "%s s, status %s" % (", ".join(_fmt(t) for t in ex.get("T_max") or []),
                                            _verdict(ex.get("T_max_status")))))
        if opt and opt.get("T_cert") is not None:
            t_rows.append(("certified for every lag up to (T_cert)",
                           ", ".join(_fmt(t) for t in opt["T_cert"]) + " s"))
        body["lag-sets"] = (
            "<figure>%s<figcaption>The lags T' = s·T for which the scenario's gains stay stable "
            "(<code>certify</code>'s <code>exact.T_intervals</code>); the red line is the "
            "scenario's largest lag.</figcaption></figure>" % figs.svg(fig) + _rows(t_rows))
    else:
        body["lag-sets"] = "<p>Not computed.</p>"

    # --- certificate
    cert_rows: list[tuple[str, Any]] = []
    if opt:
        cert_rows += [
            ("status", _verdict(opt["status"])),
            ("decay margin μ (V' ≤ −ωμV, a proved lower bound)", _fmt(opt.get("margin"))),
            ("λ_min(Q_Y1) at the verified certificate", _fmt(opt.get("lambda_min"))),
            ("P̄c", _matrix(opt.get("Pc"))),
            ("P̄o", _matrix(opt.get("Po"))),
            ("valid for every lag up to T_cert [s]",
             ", ".join(_fmt(t) for t in opt.get("T_cert") or []) or "—"),
            ("search", "%s evaluations; %s" % (_fmt(opt.get("evaluations")),
                                                _esc(str(opt.get("solver_note"))))),
        ]
    if pap:
        cert_rows += [
            ("paper's weights: status", _verdict(pap["status"])),
            ("paper's weights: λ_min(Q_Y1), Cholesky margin",
             "%s, %s" % (_fmt(pap.get("lambda_min")), _fmt(pap.get("pd_margin")))),
        ]
    body["certificate"] = (
        "<p>V = ζ̄ᵀ blkdiag(P̄c, P̄o, 1) ζ̄ (docs/theory.md §5–§7). A certificate is reported only "
        "after an independent re-verification: Q_Y1 is rebuilt from P̄c, P̄o and proved positive "
        "definite by a Cholesky factorization of Q_Y1 − margin·I with rounding accounted for.</p>"
        + _rows(cert_rows))
    exact_how = ("exact verdict decided by <code>%s</code> (docs/theory.md §3): the Lyapunov "
                 "inertia of the loop matrix with its rounding enclosed" % _esc(
                     str(ex.get("decided_by")))) if ex else "exact verdict not computed"
    body["certificate"] += "<p>%s.</p>" % exact_how

    # --- robust
    box = rob.get("box")
    rob_rows: list[tuple[str, Any]] = []
    if box:
        rob_rows += [
            ("box (%s)" % _esc(str(box.get("source"))),
             "B_scale %s, T %s [s], friction slope %s, compensation slope %s" % (
                 _esc(json.dumps(box.get("B_scale"))), _esc(json.dumps(box.get("T"))),
                 _esc(json.dumps(box.get("friction_slope"))),
                 _esc(json.dumps(box.get("compensation_slope")))))]
    re_ = rob.get("exact")
    if re_:
        rob_rows += [("robust exact (every fixed point)", "%s, decided by %s, uncovered share %s, "
                      "worst verdict %s" % (_verdict(re_.get("stable")),
                                            _esc(str(re_.get("decided_by"))),
                                            _fmt(re_.get("uncovered_share")),
                                            _fmt(re_.get("worst_verdict"))))]
    rc = rob.get("certified")
    if rc:
        rob_rows += [("robust certified (one V, time-varying parameters)",
                      "%s, decay rate %s (proved lower bound), %s" % (
                          _verdict(rc.get("status")), _fmt(rc.get("decay_rate")),
                          _esc(str(rc.get("note"))))),
                     ("common V = xᵀPx, coordinates " + _esc(str(rc.get("coordinates"))),
                      _matrix(rc.get("P")))]
    pd = rob.get("parameter_dependent")
    if pd:
        rob_rows += [("parameter-dependent V", "%s: %s" % (_verdict(pd.get("status")),
                                                          _esc(str(pd.get("note")))))]
    body["robust"] = _rows(rob_rows) if rob_rows else "<p>Not computed.</p>"

    # --- sampled
    if samp is not None:
        bs = b.get("sampled") or {}
        st = samp.get("stein_certificate") or {}
        samp_rows = [
            ("sample period h [s], observer, delay", "%s, %s, %s" % (
                _fmt(samp.get("sample_period")), _esc(str(samp.get("observer"))),
                _fmt(samp.get("delay")))),
            ("verdict (proved)", "%s, decided by %s, ρ(A_d) ≈ %s" % (
                _verdict(samp.get("verdict")), _esc(str(samp.get("decided_by"))),
                _fmt(samp.get("spectral_radius")))),
            ("largest stable period", "%s s (%s)" % (_fmt(samp.get("max_sample_period")),
                                                      _esc(str(samp.get(
                                                          "max_sample_period_status"))))),
        ]
        samp_rows += _interval_flags("stable periods", samp.get("sample_period_flags", {}) | {
            "omega_intervals": samp.get("sample_period_intervals")}, unit="s")
        samp_rows += _interval_flags("stable ω at this h", bs or None)
        sre = ((samp.get("robust") or {}).get("exact")) or {}
        if sre:
            samp_rows.append(("every fixed plant of the uncertainty box (proved by covering)",
                              "%s%s%s" % (_verdict(sre.get("stable")) if sre.get("verdict") !=
                                          "not_applicable" else _verdict("not_applicable"),
                                          ", uncovered share %s" % _fmt(sre.get("uncovered_share"))
                                          if sre.get("uncovered_share") is not None else "",
                                          " — " + _esc(sre["note"]) if sre.get("note") else "")))
        samp_rows.append(("Stein certificate V(k+1) ≤ (1 − margin)·V(k)", "%s, margin %s, "
                          "decay per sample %s" % (_verdict("certified" if st.get("certified")
                                                            else "not_certified"),
                                                   _fmt(st.get("margin")),
                                                   _fmt(st.get("decay_per_sample")))))
        src = ((samp.get("robust") or {}).get("certified")) or {}
        if src:
            samp_rows.append(("one V for the plant switching inside the box at every sample",
                              "%s%s%s" % (_verdict("certified" if src.get("certified") else
                                                   "not_applicable" if src.get("status") ==
                                                   "not_applicable" else "not_certified"),
                                          ", margin %s, decay per sample %s" % (
                                              _fmt(src.get("margin")),
                                              _fmt(src.get("decay_per_sample")))
                                          if src.get("certified") else
                                          " (%s)" % _esc(str(src.get("status"))),
                                          " — " + _esc(src["note"]) if src.get("note") else "")))
        body["sampled"] = _rows(samp_rows)
    else:
        body["sampled"] = ("<p>The scenario runs the continuous loop (<code>simulation.mode</code>"
                           " is not \"sampled\"); no sampled analysis applies.</p>")

    # --- poles
    if ex and ex.get("poles"):
        poles = ex["poles"]
        fig = figs.new(5.5, 3.6, left=0.9)
        ax = fig.add_subplot()
        ax.axvline(0.0, color="#888", lw=1)
        ax.axhline(0.0, color="#ccc", lw=0.8)
        ax.plot([p[0] for p in poles], [p[1] for p in poles], "x", color="#1d3f6e", ms=7)
        ax.set_xlabel("Re λ [1/s]")
        ax.set_ylabel("Im λ [1/s]")
        ax.set_xscale("symlog", linthresh=max(1e-3, min(abs(p[0]) for p in poles if p[0]) / 2)
                      if any(p[0] for p in poles) else 1.0)
        figs.plain_ticks(ax.xaxis)
        body["poles"] = ("<figure>%s<figcaption>The %d closed-loop poles at the scenario's gains "
                         "(double-precision estimates; the verdict above is the proof). Spectral "
                         "abscissa %s 1/s.</figcaption></figure>" % (
                             figs.svg(fig), len(poles), _fmt(ex.get("spectral_abscissa"))))
    else:
        body["poles"] = "<p>Not computed.</p>"

    # --- bounds vs simulation
    body["bounds"] = _bounds_section(figs, sc, x, s)

    # --- assumptions and warnings
    notes = []
    notes.append("Plant: ẍ = B u + disturbance per axis, with the actuator lag u' = T⁻¹(v − u) "
                 "not known to the controller; the law uses B_model (docs/theory.md §1–§2).")
    if box:
        notes.append("Robust sets: the box above; the default box is B as given and every lag "
                     "from 0 up to T.")
    if pd and pd.get("assumptions"):
        notes.append("Parameter-dependent V: " + str(pd["assumptions"]) + ".")
    pred = x.get("predicted") or {}
    if pred.get("peak_note"):
        notes.append("Peak bound: " + str(pred["peak_note"]) + ".")
    bi = (c.get("bounds") or {}).get("inputs") or {}
    if bi:
        notes.append("Bounds use the derivative bounds from %s: %s." % (bi.get("source"), ", ".join(
            "%s = %s" % (k, _fmt(v)) for k, v in sorted(bi.items()) if k != "source")))
    if x.get("soundness_note"):
        notes.append("Cross-check: " + str(x["soundness_note"]) + ".")
    warn: list[str] = []
    for name in ("certify", "bandwidth", "crosscheck", "simulate"):
        for w in r[name].get("warnings") or []:
            item = "%s: %s" % (name, w)
            if item not in warn:
                warn.append(item)
    for w in caught:
        if not any(w in item for item in warn):
            warn.append(w)
    body["assumptions"] = ("<h3>Assumptions</h3><ul>%s</ul><h3>Warnings</h3>%s" % (
        "".join("<li>%s</li>" % _esc(n) for n in notes),
        "<ul>%s</ul>" % "".join("<li>%s</li>" % _esc(w) for w in warn) if warn
        else "<p>None.</p>"))

    # --- complete results
    full = {"certify": c, "bandwidth": b, "crosscheck": x,
            "simulate": {k: v for k, v in s.items() if k not in ("times", "rows", "columns")}}
    body["results"] = ("<p>The dicts the four calls returned (the CLI's <code>--json</code>; "
                       "simulate without its recorded series).</p>" + "".join(
                           "<details><summary><code>%s</code></summary><pre>%s</pre></details>" % (
                               k, _esc(_json_text(v))) for k, v in full.items()))

    sections = "".join('<section id="%s"><h2>%s</h2>%s</section>' % (sid, title, body[sid])
                       for sid, title in SECTIONS)
    title = "adrcert certification report: " + source
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            "<title>%s</title><style>%s</style></head><body><h1>Certification report</h1>"
            "<p class=\"muted\">%s · adrcert %s</p>%s</body></html>\n" % (
                _esc(title), _CSS, _esc(source), _esc(_core.__version__),
                sections))


def _bounds_section(figs: _Figures, sc: dict[str, Any], x: dict[str, Any],
                    s: dict[str, Any]) -> str:
    import numpy as np

    pred = x.get("predicted") or {}
    sim = x.get("simulated") or {}
    n = int(sc["n"])
    cols = list(s.get("columns") or [])
    t = np.asarray(s.get("times"))
    rows = np.asarray(s.get("rows"))
    peak = pred.get("peak_e1") or [None] * n
    ult = pred.get("ultimate_e1") or [None] * n
    table = [("status of the simulation", _esc(str(sim.get("status")))),
             ("limsup |e1| per axis, tight bound (%s)" % _esc(
                 ", ".join(map(str, pred.get("peak_routes") or []))),
              ", ".join(_fmt(p) for p in peak)),
             ("limsup |e1| per axis, Lyapunov bound", ", ".join(_fmt(u) for u in ult)),
             ("simulated tail max |e1| per axis",
              ", ".join(_fmt(v) for v in sim.get("tail_max_abs_e1") or [])),
             ("tight bound ÷ simulated tail", ", ".join(
                 _fmt(v, 4) for v in (x.get("ratios") or {}).get("peak_e1") or [])),
             ("bounds against the simulated tail", "%s%s" % (
                 _verdict(x.get("soundness")), " — " + _esc(str(x["soundness_note"]))
                 if x.get("soundness_note") else ""))]
    if rows.ndim != 2 or not len(t):
        return "<p>The simulation recorded no samples.</p>" + _rows(table)
    fig = figs.new(7.5, 2.2 * n + 0.6, left=0.9)
    axes = fig.subplots(n, 1, squeeze=False, sharex=True)[:, 0]
    step = max(1, len(t) // 4000)
    off_scale: list[str] = []
    for i, ax in enumerate(axes):
        name = "e1[%d]" % i
        e1 = rows[::step, cols.index(name)] if name in cols else None
        if e1 is None:
            continue
        ax.plot(t[::step], e1, color="#1d3f6e", lw=1.0, label="e1(t), simulated")
        top = float(np.max(np.abs(e1))) if e1.size else 0.0
        ylim = top * 1.15 if top > 0 else 1.0
        for value, style, label in ((peak[i], "--", "tight bound"),
                                    (ult[i], ":", "Lyapunov bound")):
            if value is None:
                continue
            if value <= 20 * max(top, 1e-300):
                ax.axhline(value, color="#a31515", ls=style, lw=1.2, label=label)
                ax.axhline(-value, color="#a31515", ls=style, lw=1.2)
                ylim = max(ylim, value * 1.15)
            else:
                off_scale.append("axis %d: %s %s (off the plot's scale)" % (i, label,
                                                                             _fmt(value, 4)))
        ax.set_ylim(-ylim, ylim)
        ax.set_ylabel(name)
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(color="#eee")
    axes[-1].set_xlabel("t [s]")
    caption = ("e1(t) of <code>simulate</code> (the simulation <code>crosscheck</code> compares) "
               "with the bounds of <code>crosscheck</code> as ± lines. Both bound limsup |e1|: "
               "the error once the initial transient has decayed (docs/theory.md §8, §12), so "
               "the simulation is held against them on its tail only (<code>soundness</code> "
               "below).")
    if off_scale:
        caption += " " + _esc("; ".join(off_scale)) + "."
    return "<figure>%s<figcaption>%s</figcaption></figure>" % (figs.svg(fig), caption) + _rows(table)
