"""Checks one CSV answer against the JSON answer of the same request.

Usage: check_csv.py ENDPOINT VERSION JSON_FILE CSV_FILE.  Prints one
"ok - ..." / "not ok - ..." line per check and exits 1 if one failed.

Expected, from docs/api.md ("CSV" and the answer tables): the first line
"# ftmd VERSION ENDPOINT"; one column per per-point array of the JSON answer
(every array as long as omega, or t for simulate, of scalars; not
"ambiguous"), in the answer's order, named with its unit; every cell the
JSON number's text, character for character (null, unbounded, as inf);
every other member in a "# path [unit] = value" line.  The JSON is read
with its numbers kept as text, so nothing here reformats a number.
"""
import json
import sys

# docs/api.md: ratios are nondimensional, amplitudes in units of
# x_s = N/k1, the SI twins in Hz, m, s; physical inputs in SI.
UNITS = {"omega": "-", "t": "-", "mu_limit": "-", "friction_margin": "-",
         "y1": "N/k1", "y2": "N/k1", "y1_uncontrolled": "N/k1",
         "frequency_hz": "Hz", "time_s": "s", "x1": "m", "x2": "m",
         "m1": "kg", "m2": "kg", "k1": "N/m", "k2": "N/m", "c1": "N s/m",
         "c2": "N s/m", "normal_force": "N", "force": "N",
         "stroke": "N/k1", "stroke_m": "m", "friction_force": "-",
         "friction_force_n": "N"}

failed = 0


def check(name, condition, detail=""):
    global failed
    failed += not condition
    print(f"{'ok' if condition else 'not ok'} - {name}"
          + ("" if condition else f"  # {detail}"))


def text(v):
    """A value as the JSON text wrote it (numbers were kept as text)."""
    if v is None:
        return "inf"
    if v is True or v is False:
        return "true" if v else "false"
    return v


def named(path, leaf):
    return f"{path} [{UNITS[leaf]}]" if leaf in UNITS else path


def comments(path, leaf, v, out):
    if isinstance(v, dict):
        for k, m in v.items():
            comments(f"{path}.{k}", k, m, out)
    elif isinstance(v, list) and any(isinstance(e, (dict, list)) for e in v):
        for i, e in enumerate(v):
            comments(f"{path}.{i}", leaf, e, out)
    else:
        values = v if isinstance(v, list) else [v]
        out.append(f"# {named(path, leaf)} =" + "".join(" " + text(e) for e in values))


def main():
    endpoint, version, json_file, csv_file = sys.argv[1:]
    label = f"{endpoint} {json_file.rsplit('/', 1)[-1]}"
    answer = json.loads(open(json_file).read(), parse_float=str, parse_int=str)
    lines = open(csv_file).read().split("\n")
    check(f"{label}: ends in a newline", lines[-1] == "")
    lines = lines[:-1]
    check(f"{label}: first line names the version and endpoint",
          lines[0] == f"# ftmd {version} {endpoint}", lines[0])

    axis = answer["omega"] if isinstance(answer["omega"], list) else answer["t"]
    points = len(axis)
    columns = [k for k, v in answer.items()
               if isinstance(v, list) and len(v) == points and k != "ambiguous"
               and not any(isinstance(e, (dict, list)) for e in v)]
    expected_comments = []
    for k, v in answer.items():
        if k not in columns:
            comments(k, k, v, expected_comments)
    got_comments = [line for line in lines[1:] if line.startswith("#")]
    check(f"{label}: every other member in a # line, JSON text",
          got_comments == expected_comments,
          f"{got_comments[:3]} vs {expected_comments[:3]}")

    table = [line for line in lines[1:] if not line.startswith("#")]
    header = table[0].split(",")
    check(f"{label}: header is the per-point arrays with units",
          header == [named(k, k) for k in columns], f"{header} vs {columns}")
    rows = [row.split(",") for row in table[1:]]
    check(f"{label}: one row per point ({points})", len(rows) == points, len(rows))
    mismatches = [(i, c) for i, row in enumerate(rows) for c, k in enumerate(columns)
                  if row[c] != text(answer[k][i])]
    check(f"{label}: every cell is the JSON answer's text", not mismatches,
          mismatches[:3])
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
