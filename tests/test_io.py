"""Tests of sphpy.io: the TSV output format, its energy log, and their errors."""

import math
import os

import numpy as np

import sphpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphpy.errors import FormatError, InvalidParameterError, OutputError, SPHError
from sphpy.io import (
    ENERGY_COLUMNS,
    FIELDS,
    EnergyLogWriter,
    TsvData,
    TsvWriter,
    energy_log_path,
    format_header,
    parse_header,
    read_energy_log,
    read_tsv,
)

HEADER = {
    "N": 4,
    "var_smoothlength": True,
    "adap_timestep": False,
    "duration": 0.25,
    "box_width": 1.0,
    "dump_interval": 0.1,
    "kernel": "cubic_spline",
    "method": "rk2",
    "init": "shock_tube",
    "EOS": "ideal",
    "timestep": 1e-3,
    "gamma": 5 / 3,
    "mass": 1 / 7,
    "cs": 1.0,
    "alpha": 1.0,
    "beta": 2.0,
    "alpha_u": 1.0,
    "eta": 1.3,
    "cfl": 0.25,
}

# Values that %.17g must carry through bit for bit: thirds, extremes, subnormals, signed zero.
AWKWARD = [1 / 3, -2 / 3, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, 0.1, 123456789.123456789]


def frames_data(n_frames, n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n_frames, 6, n)) * 10.0 ** rng.integers(-5, 5, size=(n_frames, 6, n))


def write_file(path, header=HEADER, data=None, n_frames=3, ev=False):
    n = header["N"]
    if data is None:
        data = frames_data(n_frames, n)
    with TsvWriter(path, header) as w:
        for frame in data:
            w.write_frame(*frame)
    if ev:
        with EnergyLogWriter(energy_log_path(path)) as e:
            for k in range(len(data)):
                e.write_row(0.07 * k, 3 * k, 1e-3, 1.0, 2.0, 3.0, 1e-17)
    return data


def lines_of(path):
    with open(path, "rb") as f:
        return f.read().split(b"\n")


def write_lines(path, lines):
    with open(path, "wb") as f:
        f.write(b"\n".join(lines))


# --------------------------------------------------------------------------- round trips


def test_round_trip_is_bit_exact(tmp_path):
    path = tmp_path / "shock.tsv"
    data = frames_data(3, 4)
    data[1, 0, :] = AWKWARD[:4]
    data[2, 3, :] = AWKWARD[4:]
    write_file(path, data=data)
    got = read_tsv(path)
    assert isinstance(got, TsvData)
    assert got.n == 4 and got.n_frames == 3
    for i, name in enumerate(FIELDS):
        arr = getattr(got, name)
        assert arr.shape == (3, 4)
        # Exact equality of the bits: %.17g round-trips every double.
        assert arr.tobytes() == np.ascontiguousarray(data[:, i, :]).tobytes()
        assert not arr.flags.writeable
    assert got.header == {**HEADER, "var_smoothlength": 1, "adap_timestep": 0}
    assert isinstance(got.header["box_width"], float)
    assert isinstance(got.header["N"], int)


def test_nan_and_inf_are_values(tmp_path):
    path = tmp_path / "nan.tsv"
    data = frames_data(1, 4)
    data[0, 2, :3] = [np.nan, np.inf, -np.inf]
    write_file(path, data=data)
    got = read_tsv(path)
    assert np.isnan(got.v[0, 0]) and got.v[0, 1] == np.inf and got.v[0, 2] == -np.inf
    # glibc prints a negative NaN as "-nan": also a value.
    lines = lines_of(path)
    lines[3] = lines[3].replace(b"nan", b"-nan")
    write_lines(path, lines)
    assert np.isnan(read_tsv(path).v[0, 0])


def test_times_from_header(tmp_path):
    path = tmp_path / "t.tsv"
    write_file(path, n_frames=4)  # duration 0.25, dump 0.1: frames at 0, 0.1, 0.2, 0.25
    got = read_tsv(path)
    assert got.energy is None
    np.testing.assert_array_equal(got.times, [0.0, 0.1, 0.2, 0.25])
    assert got.times[-1] == HEADER["duration"]  # exactly


def test_times_from_energy_log(tmp_path):
    path = tmp_path / "t.tsv"
    write_file(path, n_frames=3, ev=True)
    got = read_tsv(path)
    np.testing.assert_array_equal(got.times, [0.0, 0.07, 0.14])
    assert got.energy["steps"].dtype == np.int64
    np.testing.assert_array_equal(got.energy["steps"], [0, 3, 6])


def test_energy_log_with_other_row_count_is_not_used(tmp_path):
    path = tmp_path / "t.tsv"
    write_file(path, n_frames=3)
    with EnergyLogWriter(energy_log_path(path)) as e:
        e.write_row(0.0, 0, 1e-3, 1, 2, 3, 0)
    got = read_tsv(path)
    assert got.energy is None
    np.testing.assert_allclose(got.times, [0.0, 0.1, 0.2])


def test_corrupt_energy_log_is_ignored_with_a_warning(tmp_path):
    path = tmp_path / "t.tsv"
    write_file(path, n_frames=2)
    (tmp_path / "t.ev").write_text("not an energy log\n")
    with pytest.warns(UserWarning, match="ignoring the energy log"):
        got = read_tsv(path)
    assert got.energy is None


def test_energy_log_round_trip(tmp_path):
    path = tmp_path / "run.ev"
    rows = [(0.0, 0, 0.5, 1 / 3, 2 / 3, 1.0, -0.0), (0.1, 12, 1e-300, 5e-324, np.nan, 2.0, 1e-17)]
    with EnergyLogWriter(path) as e:
        for row in rows:
            e.write_row(*row)
    assert path.read_text().splitlines()[0] == "\t".join(ENERGY_COLUMNS)
    got = read_energy_log(path)
    assert list(got) == list(ENERGY_COLUMNS)
    for i, col in enumerate(ENERGY_COLUMNS):
        want = np.array([r[i] for r in rows], dtype=float)
        assert got[col].astype(float).tobytes() == want.tobytes()


def test_frame_accessor(tmp_path):
    path = tmp_path / "f.tsv"
    data = write_file(path, n_frames=2)
    got = read_tsv(path)
    last = got.frame(-1)
    assert last["t"] == got.times[-1]
    np.testing.assert_array_equal(last["rho"], data[1, 1])
    with pytest.raises(IndexError):
        got.frame(2)


# --------------------------------------------------------------------------- headers


def test_format_header_order_and_types():
    header = {"cfl": 0.25, "extra": "x", "N": 10, "var_smoothlength": False, "duration": 1.0,
              "EOS": "ideal", "gamma": 1.4, "count": np.int64(3)}
    line = format_header(header)
    assert line == ("N=10\tvar_smoothlength=0\tduration=1\tEOS=ideal\tgamma=1.3999999999999999"
                    "\tcfl=0.25\textra=x\tcount=3")
    assert parse_header(line) == {"N": 10, "var_smoothlength": 0, "duration": 1.0, "EOS": "ideal",
                                  "gamma": 1.4, "cfl": 0.25, "extra": "x", "count": 3}


@pytest.mark.parametrize(
    "header",
    [
        {},
        {"N": 0},
        {"N": 2.0},
        {"N": True},
        {"N": 3, "kernel": "has space"},
        {"N": 3, "kernel": ""},
        {"N": 3, "bad key": 1},
        {"N": 3, "a=b": 1},
        {"N": 3, "x": [1]},
        {"N": 3, "var_smoothlength": 0.5},
    ],
)
def test_format_header_rejects(header):
    with pytest.raises(InvalidParameterError):
        format_header(header)


def test_original_header(tmp_path):
    """The original code's header: fewer keys, no mass, floats that look like ints."""
    path = tmp_path / "orig.tsv"
    head = ("N=3\tvar_smoothlength=1\tadap_timestep=1\tduration=1\tbox_width=15\t"
            "dump_interval=0.5\tkernel=cubic_spline\tmethod=rk2\tinit=colliding_streams\tEOS=isothermal")
    # The original's lines may end in a tab: accepted.
    body = "".join("\t".join(str(float(i + j)) for j in range(3)) + "\t\n" for i in range(6 * 3))
    path.write_text(head + "\n" + body)
    got = read_tsv(path)
    assert got.header["duration"] == 1.0 and isinstance(got.header["duration"], float)
    assert got.header["box_width"] == 15.0
    assert "mass" not in got.header
    assert got.header["init"] == "colliding_streams"
    np.testing.assert_array_equal(got.times, [0.0, 0.5, 1.0])
    np.testing.assert_array_equal(got.x[2], [12.0, 13.0, 14.0])


def test_minimal_header_and_unknown_keys(tmp_path):
    path = tmp_path / "min.tsv"
    path.write_text("N=1\tflavour=strawberry\tversion=2\tratio=0.5\n" + "1\n" * 6)
    got = read_tsv(path)
    assert got.header == {"N": 1, "flavour": "strawberry", "version": 2, "ratio": 0.5}
    assert got.times[0] == 0.0  # the first frame is at t = 0 whatever the header says


def test_crlf_line_endings(tmp_path):
    path = tmp_path / "crlf.tsv"
    write_file(path, n_frames=2)
    path.write_bytes(path.read_bytes().replace(b"\n", b"\r\n"))
    assert read_tsv(path).n_frames == 2


def test_trailing_blank_lines_allowed(tmp_path):
    path = tmp_path / "blank.tsv"
    write_file(path, n_frames=2)
    with open(path, "ab") as f:
        f.write(b"\n\n  \n")
    assert read_tsv(path).n_frames == 2


# --------------------------------------------------------------------------- errors


def expect_error(path, line, *fragments, **kwargs):
    with pytest.raises(FormatError) as info:
        read_tsv(path, **kwargs)
    message = str(info.value)
    assert message.startswith(f"{path} line {line}: "), message
    for fragment in fragments:
        assert fragment in message, message
    assert info.value.line == line and info.value.path == str(path)
    assert isinstance(info.value, SPHError) and isinstance(info.value, ValueError)
    assert info.value.code == 5
    return message


@pytest.mark.parametrize(
    "content, fragments",
    [
        (b"", ["found an empty file"]),
        (b"\n1\t2\n", ["found an empty line"]),
        (b"\xff\xfe\x00junk\x80\n", ["not text"]),
        (b"N=3\tjunk\n", ["key=value", "'junk'"]),
        (b"=3\n", ["key=value"]),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t0\t0\t0\t0\t0\t0\n", ["key=value", "'t'"]),
        (b"var_smoothlength=1\tduration=1\n", ["particle count N"]),
        (b"N=abc\n", ["integer for 'N'", "'abc'"]),
        (b"N=1.5\n", ["integer for 'N'"]),
        (b"N=\n", ["integer for 'N'"]),
        (b"N=1_0\n", ["integer for 'N'"]),
        (b"N=0\n", ["positive particle count"]),
        (b"N=-3\n", ["positive particle count"]),
        (b"N=3\tN=3\n", ["'N' twice"]),
        (b"N=3\tduration=soon\n", ["number for 'duration'", "'soon'"]),
        (b"N=3\tvar_smoothlength=yes\n", ["integer for 'var_smoothlength'"]),
        (b"N=3", ["newline after the header"]),
    ],
)
def test_header_errors(tmp_path, content, fragments):
    path = tmp_path / "bad.tsv"
    path.write_bytes(content)
    expect_error(path, 1, *fragments)
    expect_error(path, 1, *fragments, allow_partial=True)


def test_wrong_count_names_line_and_field(tmp_path):
    path = tmp_path / "shock.tsv"
    header = dict(HEADER, N=360)
    write_file(path, header=header, n_frames=3)
    lines = lines_of(path)
    # Line 1 is the header, lines 2-7 frame 0, so line 9 is frame 1's rho.
    lines[8] = b"\t".join(lines[8].split(b"\t")[:12])
    write_lines(path, lines)
    msg = expect_error(path, 9, "expected 360 numbers for 'rho', found 12")
    assert "incomplete" not in msg
    expect_error(path, 9, "expected 360 numbers for 'rho', found 12", allow_partial=True)


def test_too_many_numbers(tmp_path):
    path = tmp_path / "long.tsv"
    write_file(path, n_frames=2)
    lines = lines_of(path)
    lines[5] += b"\t1.0"
    write_lines(path, lines)
    expect_error(path, 6, "expected 4 numbers for 'h', found 5")


@pytest.mark.parametrize("token, shown", [(b"abc", "'abc'"), (b"1_0", "'1_0'"), (b"0x1p3", "'0x1p3'"),
                                          (b"\xff\x00", "'\\\\xff\\x00'"), (b"1.5.2", "'1.5.2'")])
def test_non_numeric_value(tmp_path, token, shown):
    path = tmp_path / "nonnum.tsv"
    write_file(path, n_frames=2)
    lines = lines_of(path)
    fields = lines[10].split(b"\t")
    fields[2] = token
    lines[10] = b"\t".join(fields)
    write_lines(path, lines)
    expect_error(path, 11, "expected a number for 'u' in column 3, found " + shown)


def test_blank_line_inside(tmp_path):
    path = tmp_path / "gap.tsv"
    write_file(path, n_frames=2)
    lines = lines_of(path)
    lines.insert(4, b"")
    write_lines(path, lines)
    expect_error(path, 5, "found an empty line")
    expect_error(path, 5, "found an empty line", allow_partial=True)


def test_first_bad_line_is_named(tmp_path):
    """A bad line followed by a blank line and more content: the bad line is reported."""
    path = tmp_path / "two.tsv"
    write_file(path, n_frames=2)
    lines = lines_of(path)
    lines[3] = b"1\t2"
    lines.insert(5, b"")
    write_lines(path, lines)
    expect_error(path, 4, "expected 4 numbers for 'v', found 2")


def test_incomplete_last_frame(tmp_path):
    path = tmp_path / "part.tsv"
    data = write_file(path, n_frames=3)
    lines = lines_of(path)
    # Keep the header, two frames and four lines of the third (trailing newline kept).
    write_lines(path, lines[: 1 + 12 + 4] + [b""])
    expect_error(path, 18, "expected 4 numbers for 'h', found the end of the file", "incomplete last frame")
    got = read_tsv(path, allow_partial=True)
    assert got.n_frames == 2
    np.testing.assert_array_equal(got.P[1], data[1, 5])


def test_truncated_last_line(tmp_path):
    path = tmp_path / "cut.tsv"
    write_file(path, n_frames=2)
    raw = path.read_bytes()
    path.write_bytes(raw[:-5])  # cut inside the last number of the last line
    expect_error(path, 13, "newline after the 4 numbers for 'P'", "truncated", "incomplete last frame")
    assert read_tsv(path, allow_partial=True).n_frames == 1


def test_truncated_mid_line_with_wrong_count(tmp_path):
    path = tmp_path / "cut2.tsv"
    write_file(path, n_frames=2)
    lines = lines_of(path)
    lines[9] = lines[9][:10]  # line 10 cut short, and nothing after it
    write_lines(path, lines[:10])
    expect_error(path, 10, "'v'", "incomplete last frame")
    assert read_tsv(path, allow_partial=True).n_frames == 1


def test_header_only_has_no_frame(tmp_path):
    path = tmp_path / "empty.tsv"
    path.write_text(format_header(HEADER) + "\n")
    expect_error(path, 2, "found none")
    expect_error(path, 2, "found none", allow_partial=True)


def test_only_partial_frame(tmp_path):
    path = tmp_path / "one.tsv"
    path.write_text(format_header(HEADER) + "\n1\t2\t3\t4\n")
    expect_error(path, 3, "expected 4 numbers for 'rho'", "incomplete last frame")
    expect_error(path, 3, "found none", allow_partial=True)


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_tsv(tmp_path / "nope.tsv")


@pytest.mark.parametrize(
    "content, line, fragment",
    [
        (b"", 1, "empty file"),
        (b"t\tsteps\tdt\n", 1, "expected the header"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\tt\n", 1, "expected the header"),
        (b"\xff\n", 1, "expected the header"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t1.5\t0\t0\t0\t0\t0\n", 2, "integer step count"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t-1\t0\t0\t0\t0\t0\n", 2, "integer step count"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t0\t0\n0\t0\t0\t0\t0\t0\t0\n", 2,
         "expected 7 numbers"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t0\t0\tx\t0\t0\t0\n\n0\t0\t0\t0\t0\t0\t0\n", 2,
         "column 4"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n\n0\t0\t0\t0\t0\t0\t0\n", 2, "empty line"),
        (b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t0\t0\t0\t0\t0\t0", 2, "truncated"),
    ],
)
def test_energy_log_errors(tmp_path, content, line, fragment):
    path = tmp_path / "bad.ev"
    path.write_bytes(content)
    with pytest.raises(FormatError) as info:
        read_energy_log(path)
    assert str(info.value).startswith(f"{path} line {line}: ")
    assert fragment in str(info.value)


def test_energy_log_partial_last_row(tmp_path):
    path = tmp_path / "p.ev"
    path.write_bytes(b"t\tsteps\tdt\tkinetic\tinternal\ttotal\tmomentum\n0\t0\t0\t0\t0\t0\t0\n0.1\t4\t0")
    with pytest.raises(FormatError, match="incomplete last row"):
        read_energy_log(path)
    got = read_energy_log(path, allow_partial=True)
    assert len(got["t"]) == 1


# --------------------------------------------------------------------------- writers


def test_energy_log_path():
    assert energy_log_path("shock.tsv") == "shock.ev"
    assert energy_log_path("out/run") == "out/run.ev"
    assert energy_log_path("a.b/run") == "a.b/run.ev"
    assert energy_log_path("x.ev") == "x.ev.ev"  # never the TSV file itself
    assert energy_log_path(os.path.join("d", "s.tsv")) == os.path.join("d", "s.ev")


def test_writer_open_errors(tmp_path):
    with pytest.raises(OutputError, match="missing"):
        TsvWriter(tmp_path / "missing" / "x.tsv", HEADER)
    with pytest.raises(OutputError, match=str(tmp_path)):
        TsvWriter(tmp_path, HEADER)  # a directory
    with pytest.raises(OutputError, match="missing"):
        EnergyLogWriter(tmp_path / "missing" / "x.ev")
    assert isinstance(OutputError("x"), OSError)


def test_bad_header_does_not_create_the_file(tmp_path):
    path = tmp_path / "never.tsv"
    with pytest.raises(InvalidParameterError):
        TsvWriter(path, {"N": -1})
    assert not path.exists()


def test_write_frame_shape_checked(tmp_path):
    with TsvWriter(tmp_path / "s.tsv", HEADER) as w:
        with pytest.raises(InvalidParameterError, match="rho must have shape"):
            w.write_frame(np.zeros(4), np.zeros(5), *np.zeros((4, 4)))
        with pytest.raises(InvalidParameterError):
            w.write_frame(*np.zeros((6, 2, 2)))
        assert w.frames == 0
    with pytest.raises(OutputError, match="closed"):
        w.write_frame(*np.zeros((6, 4)))
    w.close()  # twice is harmless


def test_write_row_checked(tmp_path):
    with EnergyLogWriter(tmp_path / "r.ev") as e:
        with pytest.raises(InvalidParameterError):
            e.write_row(0.0, 1.5, 0, 0, 0, 0, 0)
        with pytest.raises(InvalidParameterError):
            e.write_row("a", 1, 0, 0, 0, 0, 0)
        e.write_row(0.0, 2.0, 0, 0, 0, 0, 0)  # an integral float is a step count
    assert read_energy_log(tmp_path / "r.ev")["steps"].tolist() == [2]


def test_whole_frames_on_disk_between_writes(tmp_path):
    """Each frame reaches the OS in one write: the file is valid after every frame."""
    path = tmp_path / "live.tsv"
    data = frames_data(4, 4)
    w = TsvWriter(path, HEADER)
    writes = []
    real_write = w._file.write
    w._file.write = lambda b: writes.append(len(b)) or real_write(b)
    for k, frame in enumerate(data):
        w.write_frame(*frame)
        got = read_tsv(path)  # before close: nothing is held in a buffer
        assert got.n_frames == k + 1
    assert len(writes) == len(data)
    w.close()


# --------------------------------------------------------------------------- fuzzing


def valid_file_bytes():
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "v.tsv")
        write_file(path, header=dict(HEADER, N=3), n_frames=3)
        with open(path, "rb") as f:
            return f.read()


VALID = valid_file_bytes()
# Byte offsets just after each complete frame (the header is line 1, then six lines a frame).
_NEWLINES = [i + 1 for i, b in enumerate(VALID) if b == ord("\n")]
FRAME_ENDS = _NEWLINES[6::6]
FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def read_or_format_error(path, allow_partial):
    try:
        return read_tsv(path, allow_partial=allow_partial)
    except FormatError as exc:
        assert str(exc).startswith(f"{path} line ")
        return None


@FUZZ
@given(cut=st.integers(0, len(VALID)))
def test_fuzz_truncation(tmp_path, cut):
    path = tmp_path / "trunc.tsv"
    path.write_bytes(VALID[:cut])
    complete = sum(end <= cut for end in FRAME_ENDS)
    strict = read_or_format_error(path, False)
    if cut in FRAME_ENDS:
        assert strict is not None and strict.n_frames == complete
    else:
        assert strict is None
    lenient = read_or_format_error(path, True)
    if complete:
        assert lenient is not None and lenient.n_frames == complete
    else:
        assert lenient is None


@FUZZ
@given(data=st.binary(max_size=400))
def test_fuzz_random_bytes(tmp_path, data):
    path = tmp_path / "junk.tsv"
    path.write_bytes(data)
    read_or_format_error(path, False)
    read_or_format_error(path, True)


@FUZZ
@given(
    text=st.text(alphabet=st.sampled_from(list("N=0123456789.-+eE\t \nnaif_xyz\r")), max_size=200),
)
def test_fuzz_format_like_text(tmp_path, text):
    path = tmp_path / "text.tsv"
    path.write_text(text)
    read_or_format_error(path, False)
    read_or_format_error(path, True)


@FUZZ
@given(
    n=st.integers(1, 3),
    body=st.lists(
        st.lists(st.one_of(st.floats(allow_nan=True), st.sampled_from(["x", "", "1e", "--1", "nan"])),
                 max_size=4),
        max_size=14,
    ),
    end=st.sampled_from(["\n", "", "\n\n"]),
)
def test_fuzz_header_and_rows(tmp_path, n, body, end):
    path = tmp_path / "rows.tsv"
    lines = [f"N={n}\tdump_interval=0.1\tduration=1"]
    lines += ["\t".join(v if isinstance(v, str) else "%.17g" % v for v in row) for row in body]
    path.write_text("\n".join(lines) + end)
    got = read_or_format_error(path, False)
    if got is not None:
        assert got.x.shape == (got.n_frames, n) and len(got.times) == got.n_frames


@FUZZ
@given(pos=st.integers(0, len(VALID) - 1), byte=st.integers(0, 255))
def test_fuzz_byte_mutation(tmp_path, pos, byte):
    path = tmp_path / "mut.tsv"
    path.write_bytes(VALID[:pos] + bytes([byte]) + VALID[pos + 1:])
    read_or_format_error(path, False)
    read_or_format_error(path, True)


@FUZZ
@given(cut=st.integers(0, 200), junk=st.binary(max_size=30))
def test_fuzz_energy_log(tmp_path, cut, junk):
    path = tmp_path / "e.ev"
    with EnergyLogWriter(path) as e:
        for k in range(3):
            e.write_row(0.1 * k, k, 1e-3, 1 / 3, 2 / 3, 1.0, 0.0)
    raw = path.read_bytes()
    path.write_bytes(raw[:cut] + junk)
    for allow in (False, True):
        try:
            got = read_energy_log(path, allow_partial=allow)
        except FormatError:
            continue
        assert all(len(v) == len(got["t"]) for v in got.values())
        assert not math.isnan(float(got["steps"].sum()))


ENERGY_PATHS = ["shock.tsv", "out/run", ".hidden", "d/.h", "a.ev", "d.x/f", "..a.b", "a.",
                "a.b.c", "/abs/x.tsv", "x.EV", "dir/", "...", "a/b.ev/c"]


@pytest.mark.parametrize("path", ENERGY_PATHS)
def test_energy_log_path_is_one_rule(path):
    """The twin's writer (sphpy.io) and the C engine's (sph_output_energy_path)
    derive the energy log's path by the same rule."""
    from sphpy.engine.c_engine import energy_log_path as c_rule
    assert sphpy.io.energy_log_path(path) == c_rule(path)
    assert sphpy.io.energy_log_path(path) != path


@pytest.mark.parametrize("name,log", [("x.ev", "x.ev.ev"), (".hidden", ".hidden.ev")])
def test_binary_energy_log_beside_odd_names(run_binary, tmp_path, name, log):
    result = run_binary("-N", "90", "-t", "0.01", "-q", "-f", name)
    assert result.returncode == 0, result.stderr
    assert sphpy.read_tsv(tmp_path / name).x.shape == (2, 90)
    assert sphpy.io.read_energy_log(tmp_path / log)["t"][-1] == 0.01


# (1.0, 1e-8), the limit of 1e8 dumps, holds two lists of 1e8 floats (about 7 GB,
# 2.5 minutes on a loaded machine): a slow study; 1e6 dumps compare the times at large k in a second,
# and the C count at the limit is tests/c/test_engine.c's.
@pytest.mark.parametrize("span,interval", [(0.2, 0.01), (0.0, 0.01), (0.005, 0.01), (1.0, 0.3),
                                           (1.0, 1e-6), pytest.param(1.0, 1e-8, marks=pytest.mark.slow),
                                           (0.1 + 0.2, 0.1)])
def test_dump_schedule_is_the_c_one(span, interval):
    """The twin's dump times (sphpy.engine.twin.dump_times, used by Simulation)
    against the C engine's sph_dump_count / sph_dump_time."""
    from sphpy._libsph import lib
    from sphpy.engine.twin import dump_times
    count = lib.sph_dump_count(span, interval)
    c_times = [lib.sph_dump_time(k, span, interval) for k in range(1, count)] + ([span] if count else [])
    assert dump_times(0.0, span, interval) == c_times


def test_dump_schedule_refuses_just_above_1e8_dumps_as_the_c_one():
    """1.01e8 dumps: both refuse (the cheap side of the limit; 1e8 itself is the slow case above)."""
    from sphpy._libsph import lib
    from sphpy.engine.twin import dump_times
    assert lib.sph_dump_count(1.0, 0.99e-8) == -1
    with pytest.raises(sphpy.InvalidParameterError, match="more than 100000000 dumps"):
        dump_times(0.0, 1.0, 0.99e-8)
