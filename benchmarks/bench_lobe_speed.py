"""Issue 12 / 17 speed targets of the lobe engine, side by side with a previous engine.

Each case runs in a fresh interpreter (``--case NAME``), once with this checkout and once with
``PYTHONPATH=DIR`` (``--old DIR``, e.g. ``git archive <commit> | tar -x -C DIR``), alternating,
``--rounds`` times (default 2); the best CPU and wall time of each is printed with the ratio,
and the largest relative difference of the critical depths between the two engines (the
difference must stay inside the engines' stated tolerance, ``rtol_depth`` = 1 %; the depth
error estimates ``depth_error`` are printed too). A warm-up call (numba cache load) precedes
each timing. Cases (the issue 12 targets; the issue 17 report uses the same engine):

- ``is``: Insperger-Stepan 1-DOF, a_e/D 0.1 down, 400 speeds 5,000-25,000 rpm (target < 1 s);
- ``case1``, ``case2``: the two low-speed cases of issue 12, ``--n-low`` speeds (default 40)
  from 500 to 5,000 rpm (target < 5 s for 200: ``--n-low 200``); ``method='auto'`` takes the
  determinant method of :mod:`stability.floquet_det` at these speeds (uniform pitch, at least
  ``LOW_SPEED_CYCLES`` vibration cycles per tooth period), the old tree the dense engine;
- ``sdf4``: 2-DOF 4-mode speed-dependent model, 4 flutes slot, 100 speeds (target < 2 s for 400);
- ``spindle``: the built-in example spindle's speed-dependent dynamics (a_e 5 mm, 120 speeds,
  the report's lobe stage for one width);
- ``helix``: ``is`` with a 30 degree helix (issue 12: at most 2 times the straight-flute time;
  compare with the ``is`` line of the same run).

``--cold``: before the cases, the first call on an empty numba cache (a fresh
``NUMBA_CACHE_DIR`` per engine): import plus the first ``stability.lobes`` of the ``is`` cut at
two speeds, CPU and wall, new and old side by side (the compilation a fresh install pays once),
then the same call again on the cache it wrote (the warm start).

Run from the repository root: ``python benchmarks/bench_lobe_speed.py --old DIR [--cases is,case1] [--cold]``.
"""

import json
import os
import subprocess
import sys
import time

for _k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_k, "1")

CASES = ("is", "case1", "case2", "sdf4", "spindle", "helix")


def _setup(name, n_low):
    import numpy as np

    import stability
    import tooling

    if name in ("is", "helix"):
        helix = 30.0 if name == "helix" else 0.0
        cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2, helix_deg=helix),
                            coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                            radial_immersion=0.1, direction="down")
        dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
        return dyn, cut, np.linspace(5000.0, 25000.0, 400), {}
    if name in ("case1", "case2"):
        coef = tooling.CuttingCoefficients(ktc=7e8, krc=2.1e8)
        if name == "case1":
            cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2), coefficients=coef,
                                radial_immersion=1.0)
            dyn = stability.ModalModel.uncoupled(x=[(700.0, 0.015, 3e6)], y=[])
        else:
            cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=1), coefficients=coef,
                                radial_immersion=0.5)
            dyn = stability.ModalModel.uncoupled(x=[(600.0, 0.03, 5e6)], y=[(800.0, 0.02, 8e6)])
        return dyn, cut, np.linspace(500.0, 5000.0, n_low), {}
    if name == "sdf4":
        speeds = np.linspace(0.0, 26000.0, 14)
        models = []
        for r in speeds:
            soft = 1.0 - 0.12 * (r / 26000.0) ** 2
            models.append(stability.ModalModel(
                [700.0 * np.sqrt(soft), 1150.0 * np.sqrt(soft), 760.0 * np.sqrt(soft), 1300.0],
                [0.03, 0.025, 0.03, 0.02], [2.0e7 * soft, 3.5e7 * soft, 2.2e7 * soft, 5e7],
                shapes=[[1.0, 0.2], [0.3, 1.0], [0.1, 1.0], [1.0, -0.4]]))
        fq = np.linspace(1.0, 3000.0, 600)
        sdf = stability.SpeedDependentFRF(speeds, fq, np.stack([m.receptance(fq) for m in models]),
                                          modal=tuple(models))
        cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=4),
                            coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8), radial_immersion=0.5)
        return sdf, cut, np.linspace(5000.0, 25000.0, 100), {"depth_max": 2e-2}
    if name == "spindle":
        from chatterkit.app.pipeline import _speed_frf_chunk, build_spindle
        from chatterkit.app.spec import load_spec

        spec = load_spec(None)
        an = spec["analysis"]
        sp = build_spindle(spec)
        speeds = np.unique(np.concatenate(([0.0], np.linspace(0.0, an["rpm_max"], an["n_spindle_speeds"]))))
        dyn = _speed_frf_chunk(sp, speeds, spec.freq_grid(), spec["spindle"]["preload"], an["n_mode_pairs"])
        return dyn, spec.cuts()[1], spec.rpm_grid(), {"depth_max": an["depth_max"]}
    raise SystemExit(f"unknown case {name!r}; one of {', '.join(CASES)}")


def run_case(name, n_low, out):
    """In this interpreter: warm up, time ``stability.lobes`` of the case, save the depths."""
    import warnings

    import numpy as np

    import stability

    dyn, cut, rpm, kw = _setup(name, n_low)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stability.lobes(dyn, cut, rpm[:3], **kw)            # numba cache load
        w, c = time.perf_counter(), time.process_time()
        lob = stability.lobes(dyn, cut, rpm, **kw)
        wall, cpu = time.perf_counter() - w, time.process_time() - c
    np.savez(out, depth=lob.axial_depth, error=lob.depth_error)
    print(json.dumps({"wall": wall, "cpu": cpu, "file": stability.__file__, "n": int(rpm.size),
                      "steps_max": int(np.max(lob.steps))}))


def run_first_call():
    """In this interpreter: import and the first ``lobes`` of the ``is`` cut at two speeds."""
    import warnings

    w, c = time.perf_counter(), time.process_time()
    import stability
    import tooling

    cut = stability.Cut(tool=tooling.EndMill(diameter=0.02, flutes=2),
                        coefficients=tooling.CuttingCoefficients(ktc=6e8, krc=2e8),
                        radial_immersion=0.1, direction="down")
    dyn = stability.ModalModel.uncoupled(x=[(922.0, 0.011, 1.34005e6)], y=[])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stability.lobes(dyn, cut, [9000.0, 12000.0])
    print(json.dumps({"wall": time.perf_counter() - w, "cpu": time.process_time() - c,
                      "file": stability.__file__}))


def _first_call(pythonpath, cache_dir):
    env = dict(os.environ)
    root = pythonpath or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
    env["NUMBA_CACHE_DIR"] = cache_dir
    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--first-call"], env=env,
                       capture_output=True, text=True, check=True, cwd=cache_dir)
    return json.loads(r.stdout.strip().splitlines()[-1])


def _child(name, n_low, out, pythonpath=None):
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath + os.pathsep + env.get("PYTHONPATH", "")
    else:
        env["PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.pathsep + \
            env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--case", name, "--n-low", str(n_low),
                        "--out", out], env=env, capture_output=True, text=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv):
    import tempfile

    import numpy as np

    n_low = int(argv[argv.index("--n-low") + 1]) if "--n-low" in argv else 40
    if "--case" in argv:
        run_case(argv[argv.index("--case") + 1], n_low, argv[argv.index("--out") + 1])
        return
    if "--first-call" in argv:
        run_first_call()
        return
    old = argv[argv.index("--old") + 1] if "--old" in argv else None
    rounds = int(argv[argv.index("--rounds") + 1]) if "--rounds" in argv else 2
    cases = [c for c in argv[argv.index("--cases") + 1].split(",") if c] if "--cases" in argv else list(CASES)
    print(f"lobe engine, side by side (best of {rounds}; CPU and wall seconds; load "
          f"{os.getloadavg()[0]:.1f} at start on {os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory(prefix="bench-lobe-speed-") as tmp:
        if "--cold" in argv:
            res = {}
            for tag, path in (("new", None), ("old", old)):
                if tag == "old" and old is None:
                    continue
                cache = os.path.join(tmp, f"numba-cache-{tag}")
                os.makedirs(cache)
                res[tag] = (_first_call(path, cache), _first_call(path, cache))
            line = "  first call (import + lobes, 2 speeds), empty numba cache / warm cache:"
            for tag, (cold, warm) in res.items():
                line += (f" | {tag} {cold['cpu']:6.2f} s CPU {cold['wall']:6.2f} s wall / "
                         f"{warm['cpu']:5.2f} s CPU {warm['wall']:5.2f} s wall")
            if "old" in res:
                line += f" | cold new - old {res['new'][0]['cpu'] - res['old'][0]['cpu']:+.2f} s CPU"
            print(line, flush=True)
        for name in cases:
            best = {"new": None, "old": None}
            for _ in range(rounds):
                for tag, path in (("new", None), ("old", old)):
                    if tag == "old" and old is None:
                        continue
                    r = _child(name, n_low, os.path.join(tmp, f"{name}-{tag}.npz"), path)
                    b = best[tag]
                    best[tag] = r if b is None else dict(r, wall=min(b["wall"], r["wall"]),
                                                         cpu=min(b["cpu"], r["cpu"]))
            n = best["new"]
            line = (f"  {name:8s} {n.get('n', 0)} speeds (finest steps {n.get('steps_max', 0)}) "
                    f"new {n['cpu']:6.2f} s CPU {n['wall']:6.2f} s wall")
            new_d = np.load(os.path.join(tmp, f"{name}-new.npz"))
            rel_err = np.nanmax(np.where(np.isfinite(new_d["depth"]), new_d["error"] / new_d["depth"], 0.0))
            if best["old"] is not None:
                o = best["old"]
                old_d = np.load(os.path.join(tmp, f"{name}-old.npz"))
                a, b = new_d["depth"], old_d["depth"]
                fin = np.isfinite(a) & np.isfinite(b)
                diff = np.max(np.abs(a[fin] / b[fin] - 1.0)) if fin.any() else 0.0
                line += (f" | old {o['cpu']:6.2f} s CPU {o['wall']:6.2f} s wall | old/new {o['cpu'] / n['cpu']:.2f}x CPU "
                         f"{o['wall'] / n['wall']:.2f}x wall | depth new vs old max {diff:.2e}, "
                         f"finite/inf differ at {int(np.sum(np.isfinite(a) != np.isfinite(b)))}")
            line += f" | max depth_error/depth {rel_err:.2%}"
            print(line, flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
