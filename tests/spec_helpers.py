"""Spec texts shared by the tests of the command line and the pipeline (not a test module).

``modal_spec`` builds the small modal spec most of those tests start from: the Insperger &
Stepan (2004) benchmark mode (922 Hz, zeta 0.011, k = 1.34005e6 N/m; Insperger & Stepan,
"Updated semi-discretization method for periodic delay-differential equations with discrete
delay", Int. J. Numer. Meth. Eng. 61, 2004) in x and y, a 20 mm two-flute end mill, the
Altintas cutting coefficients (Kt = 6e8, Kr = 2e8 N/m^2), 10 % radial immersion, 9,000-18,000
rpm. Each test passes what it changes, section by section; ``edit_spec`` sets or deletes one
key of a TOML text.
"""

from __future__ import annotations

import json

BENCHMARK_MODE = [[922.0, 0.011, 1.34005e6]]

_BASE = """\
[spindle]
model = "modal"
x = [[922.0, 0.011, 1.34005e6]]
y = [[922.0, 0.011, 1.34005e6]]
[tool]
diameter = 0.02
flutes = 2
[material]
ktc = 6e8
krc = 2e8
[operation]
radial_immersion = 0.1
[limits]
max_rpm = 18000
[analysis]
rpm_min = 9000
rpm_max = 18000
"""


def toml_value(value) -> str:
    """A Python value (bool, number, string, list) as a TOML literal."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return repr(value)


def edit_spec(text: str, section: str, key: str, value) -> str:
    """Set (``value`` a TOML literal string, not None) or delete (None) ``key`` in ``[section]``
    of a TOML text (``section=""``: the top level); a missing section is appended."""
    out, current, done, seen = [], "", False, section == ""
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("["):
            if current == section and not done and value is not None:
                out.append(f"{key} = {value}")
                done = True
            current = s.strip("[]")
            seen = seen or current == section
        if current == section and s.split("=")[0].strip() == key:
            if value is not None and not done:
                out.append(f"{key} = {value}")
                done = True
            continue
        out.append(line)
    if current == section and not done and value is not None:
        out.append(f"{key} = {value}")
    elif not seen and value is not None:
        out += [f"[{section}]", f"{key} = {value}"]
    return "\n".join(out) + "\n"


def modal_spec(title: str | None = None, **sections: dict) -> str:
    """The benchmark modal spec with ``sections`` changed: ``analysis={"n_rpm": 31}`` sets
    keys (Python values), a value None deletes the key; ``title`` goes at the top."""
    text = _BASE
    if title is not None:
        text = edit_spec(text, "", "title", toml_value(title))
    for section, keys in sections.items():
        for key, value in keys.items():
            text = edit_spec(text, section, key, None if value is None else toml_value(value))
    return text
