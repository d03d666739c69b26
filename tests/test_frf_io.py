"""FRF readers/writers (CSV, UFF 58, npz) and form conversions on analytic single-mode FRFs."""

import math

import numpy as np
import pytest

import spindle_dyn as sd
from spindle_dyn.frf.io import FRFFileError

# single-mode oscillator: k = 2e7 N/m, f_n = 800 Hz, zeta = 0.03 (m = k / omega_n^2)
K, FN, ZETA = 2.0e7, 800.0, 0.03


def _single_mode(f):
    wn = 2 * math.pi * FN
    m = K / wn ** 2
    c = 2 * ZETA * math.sqrt(K * m)
    w = 2 * math.pi * f
    return m, c, w, 1.0 / (K - m * w ** 2 + 1j * c * w)


@pytest.fixture
def frf():
    rng = np.random.default_rng(1)
    f = np.sort(rng.uniform(1.0, 3000.0, 257))          # uneven, awkward decimals
    return sd.FRF(f, _single_mode(f)[3], "receptance", label="tap y, node 3")


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".uff", ".unv"])
@pytest.mark.parametrize("form", ["receptance", "mobility", "accelerance"])
def test_round_trip_is_exact(tmp_path, frf, suffix, form):
    src = frf.to(form)
    path = tmp_path / f"tap{suffix}"
    src.write(path)
    back = sd.read_frf(path)
    assert back.form == form
    assert np.array_equal(back.freq_hz, src.freq_hz)
    assert np.array_equal(back.values, src.values)
    assert back.label == src.label
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]   # no temp files left


def test_uff_ascii_is_close(tmp_path, frf):
    path = tmp_path / "tap.uff"
    sd.write_frf(frf, path, binary=False)
    back = sd.read_frf(path)
    assert np.allclose(back.freq_hz, frf.freq_hz, rtol=1e-5)     # pyuff: 6 digits of abscissa
    assert back.form == "receptance" and back.freq_hz.size == frf.freq_hz.size


def test_analytic_form_conversions():
    f = np.linspace(0.0, 3000.0, 301)
    m, c, w, h = _single_mode(f)
    rec = sd.FRF(f, h)
    mob = rec.to("mobility")
    acc = rec.to("accelerance")
    # closed forms of the single-DOF oscillator: Y = i w / (k - m w^2 + i c w), A = -w^2 H
    assert np.allclose(mob.values, 1j * w / (K - m * w ** 2 + 1j * c * w), rtol=1e-13, atol=0)
    assert np.allclose(acc.values, -w ** 2 / (K - m * w ** 2 + 1j * c * w), rtol=1e-13, atol=0)
    assert mob.units == "m/(s N)" and acc.units == "m/(s^2 N)"
    # static compliance 1/k; accelerance -> 1/m at high frequency
    assert rec.values[0] == pytest.approx(1 / K, rel=1e-15)
    back = sd.FRF(f[1:], acc.values[1:], "accelerance").to("receptance")
    assert np.allclose(back.values, h[1:], rtol=1e-13, atol=0)
    peak = np.argmax(np.abs(h))
    assert abs(h[peak]) == pytest.approx(1 / (2 * ZETA * K), rel=2e-3)   # |H|max ~ 1/(2 zeta k)
    with pytest.raises(sd.InputError, match="freq_hz"):
        acc.to("receptance")                                       # contains 0 Hz


def test_csv_magnitude_phase_units(tmp_path):
    f = np.linspace(100.0, 2000.0, 20)
    h = _single_mode(f)[3]
    lines = ["# measured with an impact hammer", "Frequency (Hz);Magnitude (um/N);Phase (deg)"]
    lines += [f"{float(a)!r};{float(abs(b)) * 1e6!r};{math.degrees(float(np.angle(b)))!r}"
              for a, b in zip(f, h)]
    path = tmp_path / "tap.csv"
    path.write_text("\n".join(lines) + "\n")
    frf = sd.read_frf(path)
    assert frf.form == "receptance"
    assert np.allclose(frf.values, h, rtol=1e-12, atol=0)
    # accelerance in g/N with whitespace delimiter and header fields
    a = -(2 * math.pi * f) ** 2 * h / 9.80665
    text = "# form: accelerance\n# units: g/N\nfreq re im\n" + "".join(
        f"{float(x)!r} {float(v.real)!r} {float(v.imag)!r}\n" for x, v in zip(f, a))
    path.write_text(text)
    frf = sd.read_frf(path)
    assert frf.form == "accelerance"
    assert np.allclose(frf.to("receptance").values, h, rtol=1e-12, atol=0)


def _csv(tmp_path, text, name="bad.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_csv_errors_name_file_line_column(tmp_path):
    p = _csv(tmp_path, "# units: m/N\nfreq_hz,real\n1,2\n")
    with pytest.raises(FRFFileError, match=r"bad\.csv, line 2, column 'imag'") as e:
        sd.read_frf(p)
    assert e.value.line == 2 and e.value.column == "imag" and e.value.path.endswith("bad.csv")
    p = _csv(tmp_path, "# units: furlong/N\nfreq_hz,real,imag\n1,2,3\n")
    with pytest.raises(FRFFileError, match=r"line 1, column 'units'.*unknown units.*furlong"):
        sd.read_frf(p)
    p = _csv(tmp_path, "freq_hz,real (parsec/N),imag\n1,2,3\n")
    with pytest.raises(FRFFileError, match=r"line 1, column 'real \(parsec/N\)'"):
        sd.read_frf(p)
    p = _csv(tmp_path, "# units: m/N\nfreq_hz,real,imag\n1,2,3\n2,2,3\n\n2,2,3\n")
    with pytest.raises(FRFFileError, match=r"line 6, column 'freq_hz'.*not strictly increasing"):
        sd.read_frf(p)
    p = _csv(tmp_path, "# units: m/N\nfreq_hz,real,imag\n1,2,3\n2,nan,3\n")
    with pytest.raises(FRFFileError, match=r"line 4, column 'real'.*finite"):
        sd.read_frf(p)
    p = _csv(tmp_path, "# units: m/N\nfreq_hz,real,imag\n1,2,3\n2,2\n")
    with pytest.raises(FRFFileError, match=r"line 4, column 'imag'.*missing value"):
        sd.read_frf(p)
    p = _csv(tmp_path, "# units: m/N\nfrequency,magnitude,phase\n1,2,3\n")
    with pytest.raises(FRFFileError, match=r"column 'phase'.*without units"):
        sd.read_frf(p)
    p = _csv(tmp_path, "# units: m/N\nhz,real,imag\n1,2,3\n")
    with pytest.raises(FRFFileError, match=r"line 2.*missing frequency column"):
        sd.read_frf(p)
    with pytest.raises(sd.InputError, match="path"):
        sd.read_frf(tmp_path / "tap.xlsx")
    with pytest.raises(FRFFileError, match="no such file"):
        sd.read_frf(tmp_path / "missing.csv")
    p = _csv(tmp_path, "freq_hz,real,imag\n1,2,3\n")
    with pytest.warns(sd.ChatterkitWarning, match="no units"):
        assert sd.read_frf(p).form == "receptance"


def test_npz_and_uff_errors(tmp_path):
    p = tmp_path / "bad.npz"
    np.savez(p, freq_hz=np.array([1.0, 2.0]))
    with pytest.raises(FRFFileError, match=r"bad\.npz, column 'values'.*missing"):
        sd.read_frf(p)
    np.savez(p, freq_hz=np.array([1.0, 2.0]), values=np.array([1.0, np.nan + 0j]))
    with pytest.raises(FRFFileError, match=r"column 'values'.*entry 1"):
        sd.read_frf(p)
    np.savez(p, freq_hz=np.array([2.0, 1.0]), values=np.array([1.0, 2.0 + 0j]))
    with pytest.raises(FRFFileError, match=r"column 'freq_hz'.*increasing"):
        sd.read_frf(p)
    # ASCII dataset 58 with a NaN typed into the ordinate of the second point
    p = tmp_path / "bad.uff"
    sd.FRF([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]).write(p, binary=False)
    lines = p.read_text().splitlines()
    first = next(i for i, ln in enumerate(lines) if ln.startswith("  1.00000e+00"))
    row = lines[first + 1]
    lines[first + 1] = row[:13] + "%20s" % "NaN" + row[33:]
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(FRFFileError, match=r"bad\.uff, column 'data \(ordinate\)'.*point 1"):
        sd.read_frf(p)
    with pytest.raises(FRFFileError, match="not a mobility"):
        sd.FRF([1.0, 2.0], [1.0, 2.0]).write(tmp_path / "ok.uff") or sd.read_frf(
            tmp_path / "ok.uff", form="mobility")


def test_failed_write_leaves_the_old_file(tmp_path, frf, monkeypatch):
    import spindle_dyn.frf.io as io

    path = tmp_path / "tap.csv"
    frf.write(path)
    before = path.read_bytes()

    def boom(frf_, fh):
        fh.write("partial")
        raise RuntimeError("disk full")

    monkeypatch.setattr(io, "_write_csv", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        sd.FRF([1.0, 2.0], [3.0, 4.0]).write(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tap.csv"]
