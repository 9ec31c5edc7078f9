"""A file that is not the expected layout raises ValueError: one line, naming the file and the line."""
import re

import pytest

import dpmimpact as dpm

GOOD_DATA = "2 0 0 0 0 0.1 0.16 0.2\n" + "0.01 0.02 0.003 0 0 0 0.003 0 0 0 0 0 0 0\n" * 2
GOOD_FSTAT = ("# 0.2 0\n# 0 0 0 0.1 0.16 0.2\n# 0.002 0.003 0 0 0 0\n"
              "0.2 0 -1 0.01 0.02 0 2e-06 1e-07 1.25 0.1 0 0 -1 1 0 0\n")
GOOD_LOG = "# a comment\n time F_base z_p\n0 9.4 nan\n1e-6 9.5 0.1\n"
GOOD_RESULTS = "sweep,run,status,wall_mass_kg,v0_mps,F_max_N,dir\ntable1,a,done,3.49,10,91.2,table1/a\n"

CASES = [
    # (reader, file name, content, line, message)
    (dpm.read_data, "x.data", "2 0 0 0 0 0.1 0.16\n", 1, "expected a frame header"),
    (dpm.read_data, "x.data", GOOD_DATA.replace("2 0 0", "2.5 0 0", 1), 1, "N '2.5' is not a whole number"),
    (dpm.read_data, "x.data", GOOD_DATA + "3 1 0 0 0 0.1 0.16 0.2\n" + GOOD_DATA.splitlines()[1] + "\n", 5,
     "truncated frame"),
    (dpm.read_data, "x.data", GOOD_DATA.replace("0.02 0.003", "0.02 abc", 1), 2, "z 'abc' is not a number"),
    (dpm.read_data, "x.data", GOOD_DATA.replace("0.003 0 0 0 0 0 0 0\n", "0.003 0 0 0 0 0 0\n", 1), 2,
     "expected 14 columns, found 13"),
    (dpm.read_data, "x.data", GOOD_DATA.rstrip("\n").rsplit("0.003", 1)[0] + "-0.003 0 0 0 0 0 0 0\n", 3,
     "r -0.003 m must be > 0"),
    (dpm.read_data, "x.data", GOOD_DATA.replace("0 0 0 0.1", "0 inf 0 0.1", 1), 1, "ymin 'inf' is not finite"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.replace(" 1.25 ", " "), 4, "expected 16 columns, found 15"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.replace("0.2 0 -1", "0.2 0.5 -1"), 4, "must be whole numbers"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.replace("0.2 0 -1", "0.2 3 3"), 4, "in contact with itself"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.replace(" 1.25 ", " nan "), 4, "fn 'nan' is not finite"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.splitlines()[3] + "\n", 1, "contact line before the first frame header"),
    (dpm.read_fstat, "x.fstat", GOOD_FSTAT.replace("# 0.002 0.003", "# 0.004 0.003"), 3, "rmin"),
    (dpm.read_ene, "x.ene", "time ene_kin\n0 1\n0.1\n", 3, "expected 2 columns, found 1"),
    (dpm.read_ene, "x.ene", "time time\n0 1\n", 1, "column 'time' is named twice"),
    (dpm.read_log, "impact.log", GOOD_LOG.replace("9.5", "nan"), 4, "column 'F_base' 'nan' is not finite"),
    (dpm.read_log, "impact.log", GOOD_LOG.replace("9.5", "9,5"), 4, "column 'F_base' '9,5' is not a number"),
    (dpm.read_log, "impact.log", GOOD_LOG.replace("F_base", "F_wall"), 0, "no column 'F_base'"),
    (dpm.read_json, "summary.json", '{\n  "F_max_N": 1.5,\n  "W_star_N": ,\n}\n', 3, "not JSON"),
    (dpm.read_json, "summary.json", "[1, 2]\n", 1, "not a JSON object"),
    (dpm.read_results, "results.csv", GOOD_RESULTS + "table1,b,done,x,10,91.2,table1/b\n", 3,
     "column 'wall_mass_kg': 'x' is not a number"),
    (dpm.read_results, "results.csv", GOOD_RESULTS + "table1,b,done\n", 3, "3 values for 7 columns"),
    (dpm.read_results, "results.csv", GOOD_RESULTS.replace("F_max_N,", ""), 1, "no column F_max_N"),
]


@pytest.mark.parametrize("reader,name,content,line,message", CASES,
                         ids=["%s-%d" % (c[1], i) for i, c in enumerate(CASES)])
def test_refused(tmp_path, reader, name, content, line, message):
    p = tmp_path / name
    p.write_text(content)
    with pytest.raises(ValueError) as e:
        reader(p)
    text = str(e.value)
    assert "\n" not in text
    where = re.escape(str(p)) + (" line %d" % line if line else "")
    assert re.match(where + ": ", text), text
    assert message in text, text


@pytest.mark.parametrize("reader,content", [(dpm.read_data, GOOD_DATA), (dpm.read_fstat, GOOD_FSTAT),
                                            (dpm.read_log, GOOD_LOG), (dpm.read_results, GOOD_RESULTS)])
def test_good_samples_are_read(tmp_path, reader, content):
    # the samples the cases above break are themselves accepted, so each refusal is the broken line's
    p = tmp_path / "good"
    p.write_text(content)
    assert len(reader(p)) > 0


def test_log_nan_only_in_projectile_columns(tmp_path):
    p = tmp_path / "impact.log"
    p.write_text(GOOD_LOG)
    log = dpm.read_log(p)
    assert log["z_p"].isna().tolist() == [True, False]
    assert log.attrs["comments"] == ["# a comment"]


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"nothing\.fstat: cannot read"):
        dpm.read_fstat(tmp_path / "nothing.fstat")
