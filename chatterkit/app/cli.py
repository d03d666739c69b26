"""The ``chatterkit`` command line.

::

    chatterkit report [SPEC.toml] -o DIR [--pdf] [--jobs N]   # DIR/report.html (and .pdf)
    chatterkit lobes [SPEC.toml] [-o lobes.csv] [--jobs N]     # lobe table as CSV
    chatterkit campbell [SPEC.toml] [-o campbell.csv]           # Campbell diagram as CSV
    chatterkit frf [SPEC.toml] [--rpm 0 12000] [-o frf.csv]     # tool-tip FRFs as CSV
    chatterkit example-spec                                     # a commented example spec

Without SPEC the built-in example is used (the spindle modelled on Cao & Altintas 2004, a
20 mm end mill and aluminium 7075). Progress goes to stderr, results to the named files (or to
stdout for CSV without ``-o``). Exit status: 0 success, 2 bad input (one message naming the file,
key and value), 1 a solver failure.

The heavy packages are imported with :mod:`chatterkit.app.commands`, after the arguments are
parsed, so ``chatterkit --help`` is fast.

The BLAS/LAPACK thread pools are limited to one thread per process (unless the environment
already sets ``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` or ``MKL_NUM_THREADS``): the work is
thousands of small dense eigenvalue problems and solves, where a threaded BLAS only spins (on
the 2-core reference machine a 160 x 160 ``eigvals`` took 10x the CPU with 2 threads and the
whole report 2-4x longer in the spindle steps); ``--jobs N`` is the way to use more cores.
"""

from __future__ import annotations

import argparse
import os
import sys

from chatterkit import __version__
from chatterkit.errors import ConvergenceError, InputError

#: Thread-count variables of the BLAS libraries numpy / scipy may be built with.
_BLAS_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _single_thread_blas():
    """One BLAS thread per process unless the user chose otherwise (see the module docstring).

    Only effective before numpy is first imported (the libraries read the variables on load);
    the variables are inherited by the ``--jobs`` worker processes.
    """
    if "numpy" in sys.modules or any(v in os.environ for v in _BLAS_THREAD_VARS):
        return False
    for v in _BLAS_THREAD_VARS:
        os.environ[v] = "1"
    return True


def _parser():
    p = argparse.ArgumentParser(
        prog="chatterkit",
        description="Machining dynamics: spindle model -> speed-dependent tool-tip FRFs -> "
                    "milling stability lobes -> chatter-free speeds, with a report.")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    def common(sp, jobs=True):
        sp.add_argument("spec", nargs="?", default=None,
                        help="TOML specification (default: the built-in example; see example-spec)")
        if jobs:
            sp.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                            help="parallel worker processes for the sweeps (default 1)")
        sp.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")

    r = sub.add_parser("report", help="full analysis and the HTML (optionally PDF) report")
    common(r)
    r.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="output directory (report.html is written there)")
    r.add_argument("--pdf", action="store_true", help="also write report.pdf")

    lo = sub.add_parser("lobes", help="stability lobes as CSV")
    common(lo)
    lo.add_argument("-o", "--output", metavar="FILE", help="CSV file (default: stdout)")
    lo.add_argument("--method", choices=("sd", "fd", "zoa"), help="override [analysis] method")

    ca = sub.add_parser("campbell", help="Campbell diagram of the spindle model as CSV")
    common(ca, jobs=False)
    ca.add_argument("-o", "--output", metavar="FILE", help="CSV file (default: stdout)")
    ca.add_argument("--n-speeds", type=int, default=16, metavar="N", help="number of speeds (default 16)")
    ca.add_argument("--modes", type=int, default=8, metavar="N", help="modes per speed (default 8)")

    fr = sub.add_parser("frf", help="tool-tip FRFs as CSV")
    common(fr, jobs=False)
    fr.add_argument("-o", "--output", metavar="FILE", help="CSV file (default: stdout)")
    fr.add_argument("--rpm", type=float, nargs="+", metavar="RPM",
                    help="speeds (rev/min) for the spindle model (default: 0 and [analysis] rpm_max)")

    sub.add_parser("example-spec", help="print a commented example specification")
    return p


def main(argv=None) -> int:
    """Entry point of the ``chatterkit`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 success, 2 bad input, 1 solver failure.
    """
    parser = _parser()
    args = parser.parse_args(argv)
    if args.version:
        print(f"chatterkit {__version__}")
        return 0
    if args.command is None:
        parser.print_help()
        return 2
    if getattr(args, "jobs", 1) < 1:
        parser.error(f"--jobs = {args.jobs}: must be >= 1")
    _single_thread_blas()
    # the one deferred import of the application: after the parsing (a light --help) and the
    # BLAS thread setting (read by numpy when it loads)
    from chatterkit.app import commands

    try:
        return commands.HANDLERS[args.command](args)
    except InputError as exc:
        print(f"chatterkit: error: {exc}", file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"chatterkit: solver failed: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("chatterkit: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
