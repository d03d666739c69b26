"""Time the main job: ``chatterkit report -o DIR`` on the built-in example (issue 17 targets: under
15 s cold, the first run after a fresh install, and under 5 s warm), stage by stage.

Every run is ``chatterkit report -o DIR -q`` (``chatterkit.app.cli.main``) in a fresh interpreter:

1. cold: ``NUMBA_CACHE_DIR`` pointed at an empty temporary folder, so every kernel is compiled;
2. warm: the same command again with the cache that run filled.

For each run the child prints: wall and CPU time of the whole command (interpreter start-up
excluded, imports included), the import of the command line's modules, each stage of
``chatterkit.app.pipeline.run`` (wall and CPU, from ``Analysis.timings`` / ``cpu_timings``), and
the numba compilation CPU time (from numba's ``numba:compile`` events; self time of each kernel,
its callees subtracted), with the kernels that cost most.

``--old DIR`` (a checkout of the previous engine, for example ``git archive cde6696 | tar -x -C
/tmp/old``): the same runs with ``PYTHONPATH=DIR`` (the old packages shadow the installed ones),
alternating with the new engine, printed side by side with the ratio old / new.
``--rounds N``: N cold and warm runs of each engine, the best (smallest) of each figure kept.
``--kernels K``: list the K kernels with the largest compile time (default 8).
``--first-calls``: only the first calls outside the lobe engine, cold (empty numba cache) and warm
(that cache), each in a fresh interpreter: imports, the example spindle's tool-tip FRFs at two
speeds (bearing kernel, statics, modal sums), one short time-domain simulation, and the report
figures of a small lobe diagram; wall, CPU and numba compile CPU of each (the full report takes
half an hour of wall time on a loaded machine, this a minute).
``--stages-only``: only the warm in-process stage table (``measure()``, and the old engine's in a
subprocess with ``--old``), no cold runs.

Run from the repository root: ``python benchmarks/bench_report.py [--old DIR] [--rounds N]``.
The machine may be shared: the load average is printed, and CPU seconds are the steadier figure.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

# one BLAS thread, as in the subprocesses of _side_by_side (small dense problems on 2 loaded cores)
for _k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_k, "1")

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import _side_by_side as sbs  # noqa: E402

#: The child: ``chatterkit report -o OUT -q`` with the stage timings and numba compile events.
CHILD = r"""
import json, sys, time, collections
w0, c0 = time.perf_counter(), time.process_time()
from numba.core import event

compile_self = collections.defaultdict(float)
stack = []


class _Listener(event.Listener):
    def on_start(self, ev):
        stack.append([time.process_time(), 0.0])

    def on_end(self, ev):
        t0, child = stack.pop()
        total = time.process_time() - t0
        if stack:
            stack[-1][1] += total
        d = ev.data["dispatcher"]
        compile_self[f"{d.py_func.__module__}.{d.py_func.__qualname__}"] += total - child


event.register("numba:compile", _Listener())
from chatterkit.app import pipeline
from chatterkit.app.cli import main
import chatterkit.app.commands  # noqa: F401  (the CLI imports it after parsing)
w_imp, c_imp = time.perf_counter() - w0, time.process_time() - c0
captured = {}
_run = pipeline.run


def run(*a, **k):
    captured["result"] = res = _run(*a, **k)
    return res


pipeline.run = run
rc = main(["report", "-o", sys.argv[1], "-q"])
res = captured["result"]
print(json.dumps({"rc": rc, "wall": time.perf_counter() - w0, "cpu": time.process_time() - c0,
                  "import_wall": w_imp, "import_cpu": c_imp,
                  "stages": dict(res.timings), "cpu_stages": dict(getattr(res, "cpu_timings", {}) or {}),
                  "compile_cpu": sum(compile_self.values()), "kernels": dict(compile_self)}))
"""


#: The child of ``--first-calls``: first calls outside the lobe kernels, each timed with its compile CPU.
FIRST_CHILD = r"""
import json, sys, time, collections
w0, c0 = time.perf_counter(), time.process_time()
from numba.core import event

compile_self = collections.defaultdict(float)
stack = []


class _Listener(event.Listener):
    def on_start(self, ev):
        stack.append([time.process_time(), 0.0])

    def on_end(self, ev):
        t0, child = stack.pop()
        total = time.process_time() - t0
        if stack:
            stack[-1][1] += total
        d = ev.data["dispatcher"]
        compile_self[f"{d.py_func.__module__}.{d.py_func.__qualname__}"] += total - child


event.register("numba:compile", _Listener())
rec = {"stages": {}, "cpu_stages": {}, "compile_stages": {}}


def timed(name, fn):
    w, c, k = time.perf_counter(), time.process_time(), sum(compile_self.values())
    out = fn()
    rec["stages"][name] = time.perf_counter() - w
    rec["cpu_stages"][name] = time.process_time() - c
    rec["compile_stages"][name] = sum(compile_self.values()) - k
    return out


import numpy as np
import stability
from chatterkit.app.pipeline import build_spindle
from chatterkit.app.spec import load_spec
rec["import_wall"], rec["import_cpu"] = time.perf_counter() - w0, time.process_time() - c0
spec = load_spec(None)
sp = build_spindle(spec)
an = spec["analysis"]
frf = timed("spindle FRFs, 2 speeds", lambda: sp.speed_frf(
    rpm=[0.0, 6000.0], freq_hz=spec.freq_grid(), preload=spec["spindle"]["preload"],
    point="tool_tip", n_modal=an["n_mode_pairs"]))
cut = spec.cuts()[0]
timed("simulate, 8 revolutions", lambda: stability.simulate(
    frf.modal[1], cut, 6000.0, 0.5e-3, 5e-5, revolutions=8))


def figure():
    import matplotlib
    matplotlib.use("Agg")
    from stability.report_plots import figure_to_svg
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.loglog(np.linspace(100.0, 3000.0, 50), np.linspace(1e-8, 1e-6, 50))
    svg = figure_to_svg(fig)
    plt.close(fig)
    return svg


timed("one report figure (SVG)", figure)
rec.update(wall=time.perf_counter() - w0, cpu=time.process_time() - c0,
           compile_cpu=sum(compile_self.values()), kernels=dict(compile_self))
print(json.dumps(rec))
"""


def first_calls(pythonpath=None):
    """(cold, warm) records of ``FIRST_CHILD``: fresh interpreters sharing a cache that starts empty."""
    with tempfile.TemporaryDirectory(prefix="numba-cold-") as cache:
        recs = []
        for kind in ("cold", "warm"):
            r = subprocess.run([sys.executable, "-c", FIRST_CHILD], env=sbs._env(pythonpath, cache),
                               capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"first calls failed (PYTHONPATH={pythonpath}):\n{r.stderr[-3000:]}")
            rec = json.loads(r.stdout.strip().splitlines()[-1])
            print(f"[{'previous' if pythonpath else 'new'} engine, first calls, {kind}] "
                  f"{rec['wall']:.1f} s wall, {rec['cpu']:.1f} s CPU, compile {rec['compile_cpu']:.1f} s CPU; "
                  + ", ".join(f"{k} {v:.1f}" for k, v in rec["cpu_stages"].items()), flush=True)
            recs.append(rec)
    return recs


def cli_run(out, cache, pythonpath=None):
    """Figures of one ``chatterkit report -o out -q`` in a fresh interpreter with this numba cache."""
    env = sbs._env(pythonpath, cache)
    r = subprocess.run([sys.executable, "-c", CHILD, out], env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"chatterkit report failed (PYTHONPATH={pythonpath}):\n{r.stderr[-3000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def cold_and_warm(pythonpath=None):
    """(cold, warm) figures: two runs in fresh interpreters sharing a cache that starts empty."""
    with tempfile.TemporaryDirectory(prefix="numba-cold-") as cache, \
            tempfile.TemporaryDirectory(prefix="bench-report-") as out:
        cold = cli_run(out, cache, pythonpath)
        _progress_line("cold", pythonpath, cold)
        warm = cli_run(out, cache, pythonpath)
        _progress_line("warm", pythonpath, warm)
    return cold, warm


def _progress_line(kind, pythonpath, rec):
    """One line per finished run, at once (a cold run on a loaded machine takes minutes)."""
    print(f"[{'previous' if pythonpath else 'new'} engine, {kind}] {rec['wall']:.1f} s wall, "
          f"{rec['cpu']:.1f} s CPU, compile {rec['compile_cpu']:.1f} s CPU; "
          + ", ".join(f"{k} {v:.1f}" for k, v in rec["cpu_stages"].items()), flush=True)


def _best(a, b):
    """Figure-wise minimum of two run records (nested dicts of seconds)."""
    if a is None:
        return b
    out = {}
    for k, v in a.items():
        w = b.get(k)
        if isinstance(v, dict) and isinstance(w, dict):
            out[k] = {kk: min(vv, w[kk]) if kk in w else vv for kk, vv in v.items()}
        elif isinstance(v, (int, float)) and isinstance(w, (int, float)):
            out[k] = min(v, w)
        else:
            out[k] = v
    return out


def _row(label, new, old, wall_key, cpu_key, new_stage=None, old_stage=None):
    def get(rec, key, stage):
        if rec is None:
            return None
        src = rec if stage is None else rec.get(key, {})
        return src.get(stage if stage is not None else key)

    nw, nc = get(new, wall_key, new_stage), get(new, cpu_key, new_stage)
    ow, oc = get(old, wall_key, old_stage), get(old, cpu_key, old_stage)

    def f(v):
        return f"{v:7.1f}" if isinstance(v, (int, float)) else "      -"

    line = f"  {label:<26} {f(nw)} {f(nc)}"
    if old is not None:
        line += f"   {f(ow)} {f(oc)}"
        if isinstance(oc, (int, float)) and isinstance(nc, (int, float)) and nc > 0:
            line += f"   {oc / nc:5.2f}x"
    return line


def print_run(title, new, old, n_kernels=8):
    """The side-by-side table of one kind of run (cold or warm)."""
    head = f"  {'':<26} {'wall':>7} {'CPU':>7}"
    if old is not None:
        head += f"   {'wall':>7} {'CPU':>7}   old/new CPU"
    print(f"{title}: new engine" + (" | previous engine" if old is not None else "") + " (s)")
    print(head)
    print(_row("total (imports included)", new, old, "wall", "cpu"))
    print(_row("imports", new, old, "import_wall", "import_cpu"))
    stages = list(new["stages"]) + [k for k in (old or {}).get("stages", {}) if k not in new["stages"]]
    for k in stages:
        print(_row(k, new, old, "stages", "cpu_stages", k, k))
    comp = f"  {'numba compilation (CPU)':<26} {'':>7} {new['compile_cpu']:7.1f}"
    if old is not None:
        comp += f"   {'':>7} {old['compile_cpu']:7.1f}"
    print(comp)
    if n_kernels and new["compile_cpu"] > 0.5:
        top = sorted(new["kernels"].items(), key=lambda kv: -kv[1])[:n_kernels]
        print("    largest compile times, new engine (self CPU s, callees subtracted): "
              + ", ".join(f"{k.rsplit('.', 1)[-1]} {v:.1f}" for k, v in top))
        if old is not None and old["compile_cpu"] > 0.5:
            top = sorted(old["kernels"].items(), key=lambda kv: -kv[1])[:n_kernels]
            print("    previous engine: " + ", ".join(f"{k.rsplit('.', 1)[-1]} {v:.1f}" for k, v in top))


def measure():
    """``pipeline.run`` of the built-in example in this process, --jobs 1: totals and stages."""
    from chatterkit.app.pipeline import run
    from chatterkit.app.spec import load_spec

    marks = {}

    def progress(done, total, label):
        marks.setdefault((label, done), time.process_time())

    with tempfile.TemporaryDirectory(prefix="bench-report-") as out:
        w0, c0 = time.perf_counter(), time.process_time()
        res = run(load_spec(None), jobs=1, report_dir=out, progress=progress)
        w1, c1 = time.perf_counter() - w0, time.process_time() - c0
    cpu = dict(getattr(res, "cpu_timings", {}) or {})
    if not cpu:
        # an engine without cpu_timings: the spindle stages from the progress marks
        a, b = ("spindle FRFs", 0), ("Campbell, bearings", 0)
        if a in marks and b in marks and ("Campbell, bearings", 2) in marks:
            cpu["spindle FRFs"] = marks[b] - marks[a]
            cpu["Campbell, bearings"] = marks[("Campbell, bearings", 2)] - marks[b]
    return {"wall": w1, "cpu": c1, "stages": dict(res.timings), "cpu_stages": cpu}


def _arg(name, default):
    return type(default)(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def main():
    if "--measure-only" in sys.argv:
        print(json.dumps(measure()))
        return
    old = sbs.parse_old(sys.argv)
    if "--first-calls" in sys.argv:
        rounds = _arg("--rounds", 1)
        best = {"new": [None, None], "old": [None, None]}
        for _ in range(rounds):
            for which, path in (("new", None), ("old", old)):
                if which == "old" and not old:
                    continue
                cold, warm = first_calls(path)
                best[which] = [_best(best[which][0], cold), _best(best[which][1], warm)]
        (nc, nw), (oc, ow) = best["new"], best["old"]
        n_k = _arg("--kernels", 8)
        print_run("first calls outside the lobe engine, cold (empty numba cache)", nc, oc, n_k)
        print_run("first calls outside the lobe engine, warm (the cold run's cache)", nw, ow, 0)
        for title, n, o in (("cold", nc, oc), ("warm", nw, ow)):
            print(f"  numba compile CPU per stage, {title}: " + ", ".join(
                f"{k} {v:.1f}" + (f" (previous {o['compile_stages'].get(k, float('nan')):.1f})" if o else "")
                for k, v in n["compile_stages"].items()))
        print(f"(best of {rounds}) load average during the run: {os.getloadavg()[0]:.1f}")
        return
    if "--stages-only" not in sys.argv:
        rounds = _arg("--rounds", 1)
        best = {"new": [None, None], "old": [None, None]}
        for _ in range(rounds):
            for which, path in (("new", None), ("old", old)):
                if which == "old" and not old:
                    continue
                cold, warm = cold_and_warm(path)
                best[which] = [_best(best[which][0], cold), _best(best[which][1], warm)]
        (nc, nw), (oc, ow) = best["new"], best["old"]
        n_k = _arg("--kernels", 8)
        print_run("cold: chatterkit report -o DIR, built-in example, empty numba cache (target < 15 s)",
                  nc, oc, n_k)
        print_run("warm: the same command, the cache of the cold run (target < 5 s)", nw, ow, 0)
        print(f"new engine: cold {nc['wall']:.1f} s wall / {nc['cpu']:.1f} s CPU, "
              f"warm {nw['wall']:.1f} s wall / {nw['cpu']:.1f} s CPU"
              + (f"; previous engine: cold {oc['wall']:.1f} / {oc['cpu']:.1f}, warm {ow['wall']:.1f} / "
                 f"{ow['cpu']:.1f}; old/new CPU cold {oc['cpu'] / nc['cpu']:.2f}x, warm "
                 f"{ow['cpu'] / nw['cpu']:.2f}x" if old else "")
              + f" (best of {rounds})")
    else:
        new = measure()
        prev = sbs.run_script(os.path.abspath(__file__), old) if old else None
        print(f"in process (warm), --jobs 1: {new['wall']:.1f} s wall, {new['cpu']:.1f} s CPU"
              + (f"; previous engine {prev['wall']:.1f} s wall, {prev['cpu']:.1f} s CPU" if prev else ""))
        for k, v in new["stages"].items():
            line = f"  {k:<22} {v:6.1f} s wall, {new['cpu_stages'].get(k, float('nan')):6.1f} s CPU"
            if prev and k in prev["stages"]:
                pc = prev["cpu_stages"].get(k)
                line += f"   previous {prev['stages'][k]:6.1f} s wall" + (f", {pc:6.1f} s CPU" if pc is not None else "")
            print(line)
    print(f"load average during the run: {os.getloadavg()[0]:.1f} (other processes share the cores)")


if __name__ == "__main__":
    main()
