"""Timings of modal fitting and receptance coupling (prints its figures; not a test).

Run: ``python benchmarks/bench_rcsa_fit.py``. The per-rpm coupling is compared with a baseline
that calls the single-speed coupling once per rpm (same process).
"""

import time

import numpy as np

import spindle_dyn as sd
import tooling


def best(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    true = sd.ModalModel([620.0, 1150.0, 2480.0], [0.035, 0.022, 0.015], [3.0e7, 4.5e7, 9.0e7])
    f = np.linspace(50.0, 4000.0, 2000)
    rng = np.random.default_rng(0)
    h = true.receptance(f)[:, 0, 0] * (1 + 0.01 * (rng.standard_normal(f.size)
                                                   + 1j * rng.standard_normal(f.size)) / np.sqrt(2))
    frf = sd.FRF(f, h)
    t_fit = best(lambda: sd.fit_modal(frf, 3))
    print(f"fit_modal, 3 modes, 2000 points: {t_fit * 1e3:.1f} ms")

    # spindle-like base: hollow shaft on two bearing joints
    fr = np.linspace(50.0, 6000.0, 2000)
    shaft = sd.BeamModel([tooling.BeamSection(0.4, 0.07, 0.035)], [0.05, 0.30, 0.4],
                         max_element_length=0.01, loss_factor=0.02)
    zero = np.zeros((fr.size, 2, 2), dtype=complex)
    brg = sd.Joint(k_t=2e8, k_r=1e5, c_t=2e3)
    Y = sd.couple([shaft.receptances(fr), zero, zero], [(0, 0, 1, 0, brg), (0, 1, 2, 0, brg)],
                  2 * np.pi * fr)
    nose = sd.ReceptanceSet.from_matrix(fr, Y[:, 4:6, 4:6])
    asm = tooling.ToolAssembly(tooling.shrink_fit_holder("HSK-A63", 0.012),
                               tooling.Tool(tooling.EndMill(0.012, 4, flute_length=0.026),
                                            overall_length=0.083), 0.045)
    t_tip = best(lambda: sd.tool_tip_frf(asm, nose, loss_factor=0.002))
    print(f"tool_tip_frf, 2000 frequencies: {t_tip * 1e3:.1f} ms")
    n_rpm = 20
    sets = [sd.ReceptanceSet.from_matrix(fr, nose.matrix * (1 + 0.01 * i)) for i in range(n_rpm)]
    rpm = np.linspace(0.0, 20000.0, n_rpm)
    t_speed = best(lambda: sd.tool_tip_frf(asm, sets, rpm=rpm, loss_factor=0.002), repeat=2)
    t_base = best(lambda: [sd.tool_tip_frf(asm, s, loss_factor=0.002) for s in sets], repeat=2)
    print(f"tool_tip_frf(sets, rpm=...), {n_rpm} rpm x 2000 frequencies: {t_speed * 1e3:.1f} ms "
          f"(baseline: one tool_tip_frf per rpm {t_base * 1e3:.1f} ms, ratio {t_base / t_speed:.1f}x)")


if __name__ == "__main__":
    main()
