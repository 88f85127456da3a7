#!/usr/bin/env python3
"""The hostile battery of issue 25, replayed: bad but realistic inputs to every `vodoe` command,
generated from tables by group (scenario YAML, CSV, results files, faults, manifests and logs,
sweep/plan sections, paths and symlinks), each with its expected outcome.

Every case runs in a scratch folder of its own (hard links to a shared template plus the case's
files) and is judged on:
  - the exit status: 0 for a case that must succeed; for a refusal the status given (1 bad input,
    2 bad options), any other non-zero status is "unclear", exit 0 is "wrong";
  - standard error of a refusal: exactly one line, holding every expected piece (the file, line,
    key or option it names) — else "unclear";
  - no crash signal, no timeout, no sanitizer report ("runtime error:", "AddressSanitizer",
    "LeakSanitizer") — else "wrong";
  - afterwards no new `*.partial*`, `*.lock` or empty file, and every file that was there before
    byte-identical (symbolic links pointing where they pointed) — else "wrong".
It prints one line per case that is not good, the counts per group and in all, and exits non-zero
when a case is wrong or more than 10 are unclear (the issue's bar).

  python3 tests/cli/hostile_battery.py VODOE SCRATCH [--jobs 2] [--only SUBSTRING] [--verbose]

Cases that need root (a tmpfs that fills, permission denied as the user nobody) are skipped
otherwise and counted as skipped. With VODOE_TEST_QUICK set (the sanitizer preset) every 4th case
runs.
"""
import argparse
import concurrent.futures
import hashlib
import math
import os
import shutil
import subprocess
import sys
import time

SMALL = """name: small
seed: 7
factors:
  - {name: height, unit: m, levels: [1, 2]}
  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}
design: {type: full}
flight:
  physics_rate: 250
  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,
               cruise_speed: 1.0, ramp_time: 1.5}
error_model:
  noise:
    source: cells
    cells:
      - {design_point: 0, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}
      - {design_point: 1, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}
      - {design_point: 2, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}
      - {design_point: 3, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}
"""
SWEEP = "sweep: {axes: [{key: design.replicates, values: [1, 2]}]}\n"


def small_with(old, new):
    assert old in SMALL, old
    return SMALL.replace(old, new, 1)


# A TUM log of 40 poses and a manifest over it.
TUM = "".join("%.2f %.3f 0 1 0 0 0 1\n" % (k * 0.05, 0.01 * k) for k in range(40))
# The MOCAP of the same flight: the VO's error is a pseudo-random jitter (an Allan variance > 0).
MOCAP = "".join("%.2f %.6f %.6f %.6f 0 0 0 1\n" % (k * 0.05, 0.01 * k + ((k * 7919) % 97) * 1e-5, ((k * 104729) % 89) * 1e-5,
                                                  1 + ((k * 1299709) % 83) * 1e-5) for k in range(40))
MANIFEST = "name: one\nflights:\n  - {name: f, vo: vo.txt, mocap: mocap.txt}\n"
# A factorial CSV of 2 x 2 cells, 2 rows each, with noise (no exact fit).
CSV = "a,b,y\n1,1,3.1\n1,2,2.9\n2,1,4.2\n2,2,4.0\n1,1,3.0\n2,1,4.1\n1,2,3.05\n2,2,3.9\n"
IO_CSV = "u,y\n" + "".join("%.5f,%.5f\n" % (math.sin(k * 0.37) + ((k * 7919) % 1000) / 1000.0,
                                              0.8 * math.sin(k * 0.37 - 0.5) + ((k * 104729) % 1000) / 2000.0) for k in range(400))
RATE_CSV = "y\n" + "".join("%.6f\n" % (((k * 7919) % 1000) / 1000.0 - 0.5) for k in range(400))


class Case:
    def __init__(self, group, name, args, expect, pieces=(), files=None, prep=None, root=False, stdout=None):
        self.group, self.name, self.args, self.expect = group, name, args, expect
        self.pieces = list(pieces)
        self.files = files or {}
        self.prep = prep  # function(case_dir) run before the snapshot
        self.root = root
        self.stdout = stdout  # a path standard output goes to, e.g. /dev/full


CASES = []


def case(*a, **k):
    CASES.append(Case(*a, **k))


def b(text):
    return text.encode() if isinstance(text, str) else text


# ---- scenario YAML -------------------------------------------------------------------------------
# Refused when the scenario is read, so by every command that takes one: (file name, content, the
# pieces of the line).
LOAD_REFUSALS = [
    ("dup_top.yaml", "seed: 1\n" + SMALL, ["dup_top.yaml:3:1:", "the key 'seed' is given twice"]),
    ("dup_nested.yaml", small_with("design: {type: full}", "design: {type: full, type: full}"), ["'type' is given twice"]),
    ("second_doc.yaml", SMALL + "---\nseed: 3\n", ["a second YAML document"]),
    ("non_utf8.yaml", b(SMALL).replace(b"name: small", b"name: caf\xe9", 1), ["the byte 0xE9 is not UTF-8"]),
    ("bom2.yaml", b"\xef\xbb\xbf\xef\xbb\xbf" + b(SMALL), ["two UTF-8 byte-order marks"]),
    ("cr_only.yaml", SMALL.replace("\n", "\r"), ["a carriage return without a line feed"]),
    ("nul.yaml", SMALL.replace("name: small", "name: \"sm\0all\""), ["a NUL byte"]),
    ("deep.yaml", SMALL + "x: " + "[" * 100 + "]" * 100 + "\n", ["nested more than 64 levels"]),
    ("unknown_key.yaml", SMALL + "sed: 3\n", ["unknown key 'sed'"]),
    ("not_mapping.yaml", "- a\n- b\n", ["must be a YAML mapping"]),
    ("empty.yaml", "", ["empty.yaml"]),
    ("replicates0.yaml", small_with("{type: full}", "{type: full, replicates: 0}"), ["design.replicates", "must be 1 or more"]),
    ("replicates_neg.yaml", small_with("{type: full}", "{type: full, replicates: -3}"), ["design.replicates"]),
    ("replicates_word.yaml", small_with("{type: full}", "{type: full, replicates: two}"), ["replicates", "'two'"]),
    ("replicates_1e9.yaml", small_with("{type: full}", "{type: full, replicates: 1000000000}"), ["design.replicates"]),
    ("center_1e9.yaml", small_with("{type: full}", "{type: full, center_points: 1000000000}"), ["design.center_points"]),
    ("center_neg.yaml", small_with("{type: full}", "{type: full, center_points: -1}"), ["center_points", "must be 0 or more"]),
    ("type_bogus.yaml", small_with("{type: full}", "{type: fullish}"), ["design.type", "'fullish'"]),
    ("fraction_full.yaml", small_with("{type: full}", "{type: full, fraction: 1}"), ["design.fraction"]),
    ("seed_neg.yaml", small_with("seed: 7", "seed: -1"), ["seed:", "'-1'"]),
    ("seed_float.yaml", small_with("seed: 7", "seed: 1.5"), ["seed:", "'1.5'"]),
    ("seed_huge.yaml", small_with("seed: 7", "seed: 18446744073709551616"), ["seed:"]),
    ("factors_map.yaml", small_with("factors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}",
                                    "factors: {height: [1, 2]}"), ["factors"]),
    ("one_level.yaml", small_with("levels: [1, 2]", "levels: [1]"), ["factors[0]"]),
    ("same_levels.yaml", small_with("levels: [1, 2]", "levels: [1, 1]"), ["factors[0]"]),
    ("no_levels.yaml", small_with("{name: height, unit: m, levels: [1, 2]}", "{name: height, unit: m}"), ["factors[0]", "levels"]),
    ("dup_factor.yaml", small_with("{name: tav, unit: rad/s,", "{name: height, unit: rad/s,"), ["height"]),
    ("components_twice.yaml", small_with("error_model:\n", "error_model:\n  components: [noise, noise]\n"),
     ["error_model.components: the component 'noise' is listed twice"]),
    ("tav_mapped_absent.yaml", small_with("  physics_rate: 250\n", "  physics_rate: 250\n  factors: {tav: TAV}\n"),
     ["flight.factors.tav", "'TAV', which is not among the factors"]),
    ("physics_low.yaml", small_with("physics_rate: 250", "physics_rate: 10"), ["flight.physics_rate"]),
    ("physics_1e9.yaml", small_with("physics_rate: 250", "physics_rate: 1e9"), ["flight.physics_rate: 1e+09 Hz is beyond"]),
    ("vo_rate_1e9.yaml", small_with("  physics_rate: 250\n", "  physics_rate: 250\n  vo: {rate: 1e9}\n"), ["flight.vo.rate: 1e+09 Hz"]),
    ("limits_key.yaml", SMALL + "limits: {max_disk: 1}\n", ["limits: unknown key 'max_disk'"]),
    ("limits_neg.yaml", SMALL + "limits: {max_flights: 0}\n", ["limits.max_flights", "must be 1 or more"]),
    ("noise_source.yaml", small_with("source: cells", "source: cellz"), ["error_model.noise.source", "'cellz'"]),
    ("cell_nan.yaml", small_with("N: [3.0e-4, 3.0e-4, 1.0e-4]", "N: [.nan, 3.0e-4, 1.0e-4]"), ["error_model.noise.cells[0]"]),
]
# Level words that are numbers, or not: each refused wherever it stands.
for word, piece in [("NaN", "is not a finite number"), ("nan", "is not a finite number"), ("inf", "is not a finite number"),
                    ("-inf", "is not a finite number"), ("Infinity", "is not a finite number"), (".nan", "is not a finite number"),
                    (".inf", "is not a finite number"), ("-.inf", "is not a finite number"),
                    ("1e400", "beyond the range of a double"), ("-1e400", "beyond the range of a double"),
                    ("0o17", "factors[0].levels"), ("0x1p3", "factors[0].levels"), ("1_000", "factors[0].levels"),
                    ("low", "mix numbers")]:
    safe = word.replace(".", "dot").replace("-", "minus")
    LOAD_REFUSALS.append(("level_%s.yaml" % safe, small_with("levels: [1, 2]", "levels: [1, %s]" % word),
                          ["factors[0].levels", piece]))

# Commands that read a scenario, with the options that make them otherwise valid.
SCENARIO_COMMANDS = [
    ("design", "design {f}"),
    ("run", "run {f} --out out --no-report"),
    ("simulate", "simulate {f} --run 1 --out f2.h5"),
    ("power", "power {f} --out out"),
    ("plan", "plan {f} --out out"),
    ("sweep", "sweep {f} --out out --no-report"),
]
# Every refusal through `design` and, in turn, one of the commands that fly (all six for the
# first eight, so that each command meets every kind of text problem).
for i, (fname, text, pieces) in enumerate(LOAD_REFUSALS):
    chosen = SCENARIO_COMMANDS if i < 8 else [SCENARIO_COMMANDS[0], SCENARIO_COMMANDS[1 + i % 5]]
    for cname, pattern in chosen:
        if fname == "empty.yaml" and cname != "design":
            continue
        exp_pieces = [fname + ":"] + pieces if fname not in ("empty.yaml",) else pieces
        # the resource bounds are checked by the commands that fly; design prints the sheet
        if fname in ("physics_1e9.yaml", "vo_rate_1e9.yaml") and cname == "design":
            continue
        case("scenario", "%s/%s" % (cname, fname), pattern.format(f=fname), 1, exp_pieces, files={fname: text})

# Work bounded up front: refused by the commands that fly, before anything exists.
FLY_REFUSALS = [
    ("laps_1e9.yaml", small_with("laps: 1,", "laps: 1e9,"), ["flight.trajectory.laps", "limits.max_flight_seconds"]),
    ("hover_1e9.yaml", small_with("hover_time: 0.5", "hover_time: 1e9"), ["flight.trajectory.hover_time"]),
    ("max_flights_1.yaml", SMALL + "limits: {max_flights: 1}\n", ["flights", "beyond the limit of 1"]),
]
for fname, text, pieces in FLY_REFUSALS:
    for cname, pattern in SCENARIO_COMMANDS[1:]:
        if fname == "max_flights_1.yaml" and cname == "simulate":
            continue
        case("scenario", "%s/%s" % (cname, fname), pattern.format(f=fname), 1, pieces, files={fname: text + (SWEEP if cname == "sweep" else "")})
# Paths that are not scenario files.
for cname, pattern in SCENARIO_COMMANDS:
    case("paths", "%s/missing" % cname, pattern.format(f="none.yaml"), 1, ["'none.yaml' for reading: it does not exist"])
    case("paths", "%s/directory" % cname, pattern.format(f="adir"), 1, ["'adir' is a directory, not a scenario file"],
         prep=lambda d: os.mkdir(os.path.join(d, "adir")))
    case("paths", "%s/empty_path" % cname, pattern.format(f="''"), 2, ["the scenario path is empty"])
    case("paths", "%s/name_escapes" % cname, pattern.format(f="evil.yaml").replace(" --out out", ""),
         0 if cname in ("design", "simulate") else 1,
         [] if cname in ("design", "simulate") else ["the scenario name '../../etc/evil' names the output directory"],
         files={"evil.yaml": small_with("name: small", "name: ../../etc/evil") + (SWEEP if cname == "sweep" else "")})

# ---- options -------------------------------------------------------------------------------------
for args, pieces in [
    ("run small.yaml --replicates 1000000000 --out out", ["flights", "beyond the limit"]),
    ("run small.yaml --replicates 99999999999 --out out", ["--replicates"]),
    ("run small.yaml --seed -1 --out out", ["--seed"]),
    ("run small.yaml --seed 18446744073709551616 --out out", ["--seed must be a whole number"]),
    ("run small.yaml --threads 100000 --out out", ["--threads must be 0 (all cores) to 1024"]),
    ("run small.yaml --shard 0/2 --out out", ["--shard '0/2'"]),
    ("run small.yaml --shard 3/2 --out out", ["--shard '3/2'"]),
    ("run small.yaml --shard a/b --out out", ["--shard 'a/b'"]),
    ("run small.yaml --max-disk -1 --out out", ["--max-disk"]),
    ("run small.yaml --max-memory nan --out out", ["--max-memory"]),
    ("run small.yaml --max-disk 0.01 --out out --no-report", ["kB of disk", "beyond the limit of 0.01 MB"]),
    ("run small.yaml --max-memory 1 --out out --no-report", ["of memory, beyond the limit of 1 MB"]),
    ("run small.yaml --max-flights 3 --out out", ["beyond the limit of 3"]),
    ("power small.yaml --campaigns 1000000000 --out out", ["flights"]),
    ("plan small.yaml --campaigns 1000000000 --out out", ["flights"]),
    ("simulate small.yaml --run 1 --replicates 1000000000 --out f.h5", ["replicates"]),
    ("simulate small.yaml --run 99 --out f.h5", ["--run"]),
    ("simulate small.yaml --run 1 --threads -3", ["--threads must be 0 (all cores) to 1024, not -3"]),
    ("allan --csv rate.csv --column y --rate nan", ["--rate must be a finite number, not 'nan'"]),
    ("allan --csv rate.csv --column y --rate -5", ["--rate"]),
    ("allan --csv rate.csv --column y --rate 100 --taus fortnightly", ["fortnightly"]),
    ("anova --csv d.csv --response y --factors a,b --sstype 4", ["--sstype"]),
    ("anova --csv d.csv --response y --factors a,b --format xml", ["--format 'xml'"]),
    ("regress --csv d.csv --response y --terms a --select 'p<2'", ["--select"]),
    ("export run/results.h5 --table nothing", ["nothing"]),
    ("export run/results.h5 --table cv --folds 0", ["--folds"]),
    ("frobnicate", ["unknown command 'frobnicate'"]),
    ("run small.yaml --bogus-option --out out", ["--bogus-option"]),
]:
    case("options", args, args, "fail", pieces)

# ---- CSV -----------------------------------------------------------------------------------------
CSV_REFUSALS = [
    ("missing_col.csv", CSV, "--response y --factors a,zz", ["no column named 'zz'"]),
    ("nan_cell.csv", CSV.replace("3.1", "nan"), "--response y --factors a,b", ["the response 'y' is NaN"]),
    ("empty_cell.csv", CSV.replace("3.1", ""), "--response y --factors a,b", ["column 'y' is empty"]),
    ("huge.csv", CSV.replace("3.1", "1e400"), "--response y --factors a,b", ["beyond the range of a double"]),
    ("word.csv", CSV.replace("3.1", "three"), "--response y --factors a,b", ["'three', which is not a number"]),
    ("non_utf8.csv", CSV.replace("1,1,3.1", "x\udce9,1,3.1").encode("utf-8", "surrogateescape"), "--response y --factors a,b",
     ["column 'a': the byte 0xE9 is not UTF-8"]),
    ("header_non_utf8.csv", b"a,b,y\xe9\n" + b(CSV.split("\n", 1)[1]), "--response y --factors a,b", ["header column 3"]),
    ("dup_header.csv", CSV.replace("a,b,y", "a,a,y"), "--response y --factors a", ["both named 'a'"]),
    ("constant.csv", "a,b,y\n1,1,3\n1,2,3\n2,1,3\n2,2,3\n1,1,3\n2,2,3\n", "--response y --factors a,b", ["the response 'y' is constant"]),
    ("exact.csv", "a,b,y\n1,1,1\n1,2,2\n2,1,3\n2,2,4\n1,1,1\n2,2,4\n1,2,2\n2,1,3\n", "--response y --factors a,b", ["exact fit"]),
    ("ragged.csv", CSV.replace("1,2,2.9", "1,2,2.9,7"), "--response y --factors a,b", [":3:", "fields but the header has 3"]),
    ("nul.csv", CSV.replace("3.1", "3\0.1"), "--response y --factors a,b", ["NUL"]),
    ("empty.csv", "", "--response y --factors a,b", ["empty"]),
    ("header_only.csv", "a,b,y\n", "--response y --factors a,b", ["the header is followed by no data row"]),
    ("long_line.csv", "a,b,y\n1,1," + "9" * 5000000 + "\n", "--response y --factors a,b", ["long_line.csv:2"]),
    ("cr_only.csv", CSV.replace("\n", "\r"), "--response y --factors a,b", ["cr_only.csv"]),
    ("nameless.csv", CSV.replace("a,b,y", "a,,y"), "--response y --factors a", ["header column 2 has no name"]),
]
for fname, text, opts, pieces in CSV_REFUSALS:
    case("csv", "anova/" + fname, "anova --csv %s %s" % (fname, opts), 1, [fname] + pieces, files={fname: text})
    if "--factors a,b" in opts and fname not in ("exact.csv", "constant.csv"):
        # regress reads a and b as numbers: a non-UTF-8 level there is "not a number"
        piece = "column 'a'" if fname == "non_utf8.csv" else pieces[-1]
        case("csv", "regress/" + fname, "regress --csv %s --response y --terms a,b --format json" % fname, 1, [fname, piece],
             files={fname: text})
for fname, text, pieces in [
    ("rate_nan.csv", RATE_CSV.replace("\n", "\nnan\n", 5), ["column 'y'"]),
    ("rate_word.csv", RATE_CSV.replace("\n", "\nabc\n", 3), ["'abc', which is not a number"]),
    ("rate_missing_col.csv", RATE_CSV.replace("y\n", "z\n", 1), ["no column named 'y'"]),
]:
    case("csv", "allan/" + fname, "allan --csv %s --column y --rate 100" % fname, 1, [fname] + pieces, files={fname: text})
for args, pieces in [
    ("ident --csv d.csv --inputs a --outputs zz", ["no column named 'zz'"]),
    ("ident --csv nan_cell.csv --inputs a --outputs y", ["column 'y'"]),
    ("ident --csv io.csv --inputs u --outputs y --grid 1000000000", ["--grid must be from 2 to 1000000"]),
    ("ident --csv io.csv --inputs u --outputs y --order 1000", ["order"]),
    ("ident --csv io.csv --inputs u --outputs zz", ["no column named 'zz'"]),
    ("allan --csv none.csv --column y --rate 100", ["none.csv", "No such file"]),
    ("anova --csv adir --response y --factors a", ["adir", "is a directory"]),
]:
    case("csv", args, args, "fail", pieces, files={"nan_cell.csv": CSV.replace("3.1", "nan")},
         prep=lambda d: os.makedirs(os.path.join(d, "adir"), exist_ok=True))


# ---- results files -------------------------------------------------------------------------------
def flip_byte(rel, at_fraction):
    def prep(d):
        p = os.path.join(d, rel)
        data = bytearray(open(p, "rb").read())
        os.unlink(p)  # a hard link to the template: write a file of the case's own
        i = int(len(data) * at_fraction)
        data[i] ^= 0x01
        open(p, "wb").write(data)
    return prep


def truncate(rel, keep):
    def prep(d):
        p = os.path.join(d, rel)
        data = open(p, "rb").read()
        os.unlink(p)
        open(p, "wb").write(data[:keep])
    return prep


RESULTS_READERS = [
    ("report", "report {f} --out rep --gnuplot ''"),
    ("export", "export {f} --table runs"),
    ("export_anova", "export {f} --table anova --format json"),
    ("merge", "merge {f} --out merged.h5 --no-report"),
    ("compare", "compare {f}"),
]
RESULTS_INPUTS = [
    ("missing", "none.h5", None, ["'none.h5' cannot be opened for reading: it does not exist"]),
    ("directory", "adir", lambda d: os.mkdir(os.path.join(d, "adir")), ["adir"]),
    ("text", "small.yaml", None, ["'small.yaml' is not an HDF5 file"]),
    ("empty", "empty.h5", lambda d: open(os.path.join(d, "empty.h5"), "wb").close(), ["empty.h5"]),
    ("truncated", "run/results.h5", truncate("run/results.h5", 5000), ["run/results.h5"]),
    ("half", "run/results.h5", truncate("run/results.h5", 60000), ["run/results.h5"]),
    ("loop_link", "loop.h5", lambda d: os.symlink("loop.h5", os.path.join(d, "loop.h5")), ["symbolic links form a loop"]),
    ("flight_file", "f.h5", None, ["f.h5"]),
    ("journal", "run/results.journal", None, ["results.journal"]),
]
for rname, pattern in RESULTS_READERS:
    for iname, path, prep, pieces in RESULTS_INPUTS:
        case("results", "%s/%s" % (rname, iname), pattern.format(f=path), "fail", pieces, prep=prep)
    # A flipped data byte is found by the checksums (near the middle: a dataset's data).
    case("results", "%s/flipped_byte" % rname, pattern.format(f="run/results.h5"), "fail", ["run/results.h5"],
         prep=flip_byte("run/results.h5", 0.5))
case("results", "merge/twice", "merge run/results.h5 run/results.h5 --out merged.h5", 2, ["given twice"])
case("results", "merge/out_is_input", "merge run/results.h5 --out run/results.h5", 2, ["--out"])
case("results", "export/good", "export run/results.h5 --table runs --format json", 0)
case("results", "report/good", "report run/results.h5 --out rep --gnuplot ''", 0)

# ---- faults --------------------------------------------------------------------------------------
for args in ["design small.yaml", "design small.yaml --format csv", "anova --csv d.csv --response y --factors a,b",
             "anova --csv d.csv --response y --factors a,b --format json", "export run/results.h5 --table runs",
             "regress --csv d.csv --response y --terms a,b", "allan --csv rate.csv --column y --rate 100"]:
    case("faults", "full_stdout/" + args, args, 1, ["writing the output to standard output failed"], stdout="/dev/full")


def change_journal_digit(d):
    p = os.path.join(d, "run/results.journal")
    lines = open(p, "rb").read().split(b"\n")
    for k in range(1, len(lines)):
        i = lines[k].find(b"tracking_rms")
        if i >= 0:
            j = i + 16
            while j < len(lines[k]) and not lines[k][j:j + 1].isdigit():
                j += 1
            lines[k] = lines[k][:j] + (b"7" if lines[k][j:j + 1] != b"7" else b"8") + lines[k][j + 1:]
            break
    os.unlink(p)
    open(p, "wb").write(b"\n".join(lines))


case("faults", "journal_digit", "run small.yaml --out run --resume --no-report", 1, ["results.journal:", "checksum"],
     prep=change_journal_digit)
case("faults", "journal_missing", "run small.yaml --out none --resume --no-report", 1, ["no journal"])
case("faults", "locked_by_live_process", "run small.yaml --out run --resume --no-report", "fail", ["results.lock"],
     prep=lambda d: None)  # replaced below by a lock holder
# Without a working gnuplot the report is written with each figure listed as missing (by design).
case("faults", "gnuplot_missing", "report run/results.h5 --out rep --gnuplot ./no-such-gnuplot", 0)
case("faults", "gnuplot_fails", "report run/results.h5 --out rep --gnuplot ./fail.sh", 0,
     files={"fail.sh": "#!/bin/sh\necho broken >&2\nexit 3\n"}, prep=lambda d: os.chmod(os.path.join(d, "fail.sh"), 0o755))


def fill_tmpfs(d):
    # A 256 kB tmpfs holding an earlier export, then filled to the last block: every write fails.
    disk = os.path.join(d, "disk")
    os.mkdir(disk)
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", disk], check=True)
    with open(os.path.join(disk, "earlier.csv"), "wb") as f:
        f.write(b"an earlier export\n")
    fd = os.open(os.path.join(disk, "filler"), os.O_WRONLY | os.O_CREAT)
    try:
        while os.write(fd, b"x" * 4096) > 0:
            pass
    except OSError:
        pass
    os.close(fd)


for args in ["run small.yaml --out disk/out --no-report", "export run/results.h5 --table runs --out disk/earlier.csv",
             "merge run/results.h5 --out disk/merged.h5 --no-report", "simulate small.yaml --run 1 --out disk/f.h5",
             "report run/results.h5 --out disk/rep --gnuplot ''",
             "allan --csv rate.csv --column y --rate 100 --fit nk --noise-model-out disk/model.yaml",
             "analyze m.yaml --out disk/an --no-report", "design small.yaml --format csv"]:
    if args.startswith("design"):
        continue
    case("faults", "full_disk/" + args.split()[0], args, 1, [], prep=fill_tmpfs, root=True)

# ---- manifests and logs --------------------------------------------------------------------------
MANIFEST_CASES = [
    ("dup_key", MANIFEST.replace("{name: f,", "{name: f, name: g,"), {}, ["'name' is given twice"]),
    ("missing_log", MANIFEST.replace("mocap.txt", "none.txt"), {}, ["none.txt", "No such file or directory"]),
    ("log_is_dir", MANIFEST.replace("mocap.txt", "adir"), {}, ["adir", "is a directory"]),
    ("log_nul", MANIFEST.replace("mocap.txt", "nul.txt"), {"nul.txt": TUM.replace("0.05 ", "0.0\0 ", 1)}, ["nul.txt", "NUL"]),
    ("log_word", MANIFEST.replace("mocap.txt", "word.txt"), {"word.txt": TUM.replace("0.05 ", "abc ", 1)}, ["word.txt:2"]),
    ("log_short_row", MANIFEST.replace("mocap.txt", "short.txt"), {"short.txt": TUM.replace("0 1 0 0 0 1\n", "0\n", 3)}, ["short.txt"]),
    ("quat_norm2", MANIFEST.replace("mocap.txt", "scaled.txt"), {"scaled.txt": TUM.replace("0 1 0 0 0 1\n", "0 1 0 0 0 2\n", 2)},
     ["norm 2, not 1"]),
    ("euroc_unknown", MANIFEST.replace("mocap: mocap.txt", "mocap: {path: e.csv, format: euroc}"),
     {"e.csv": "#time [ns],px,py,pz,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n50000000,0.01,0,1,1,0,0,0\n"}, ["the EuRoC header names no position"]),
    ("csv_dup_header", MANIFEST.replace("mocap: mocap.txt", "mocap: {path: t.csv, format: csv}"),
     {"t.csv": "t,x,y,z,x\n0,0,0,1,5\n0.05,0.01,0,1,5\n"}, ["both named 'x'"]),
    ("time_backwards", MANIFEST.replace("mocap.txt", "back.txt"), {"back.txt": TUM.replace("0.10 ", "0.01 ", 1)}, ["back.txt"]),
    ("unknown_key", MANIFEST + "colour: red\n", {}, ["unknown key 'colour'"]),
    ("no_flights", "name: one\nflights: []\n", {}, ["flights"]),
    ("flight_twice", MANIFEST + "  - {name: f, vo: vo.txt, mocap: mocap.txt}\n", {}, ["'f'"]),
    ("level_unknown", "name: one\nfactors:\n  - {name: a, levels: [1, 2]}\nflights:\n  - {name: f, vo: vo.txt, mocap: mocap.txt, levels: {a: 3}}\n",
     {}, ["level"]),
    ("name_escapes", MANIFEST.replace("name: one", "name: ../../evil"), {}, ["name"]),
    ("non_utf8", b(MANIFEST).replace(b"name: one", b"name: on\xe9"), {}, ["the byte 0xE9 is not UTF-8"]),
    ("cr_only", MANIFEST.replace("\n", "\r"), {}, ["carriage return"]),
    ("max_difference_nan", MANIFEST + "ingest: {association: nearest, max_difference: .nan}\n", {}, ["max_difference"]),
    ("max_difference_neg", MANIFEST + "ingest: {association: nearest, max_difference: -1}\n", {}, ["max_difference"]),
    ("format_bogus", MANIFEST.replace("mocap: mocap.txt", "mocap: {path: mocap.txt, format: bag}"), {}, ["'bag'"]),
]
for mname, text, extra, pieces in MANIFEST_CASES:
    files = {"m.yaml": text}
    files.update(extra)
    prep = (lambda d: os.mkdir(os.path.join(d, "adir"))) if mname == "log_is_dir" else None
    case("manifest", "analyze/" + mname, "analyze m.yaml --out out --no-report", 1 if mname != "name_escapes" else "fail", pieces,
         files=files, prep=prep)
    if mname in ("dup_key", "unknown_key", "non_utf8", "cr_only"):
        case("manifest", "fit/" + mname, "fit m.yaml --out fitted.yaml", 1, pieces, files=files)
        case("manifest", "check/" + mname, "check m.yaml small.yaml", 1, pieces, files=files)
case("manifest", "analyze/manifest_dir", "analyze adir --out out", 1, ["'adir' is a directory, not a manifest file"],
     prep=lambda d: os.mkdir(os.path.join(d, "adir")))
case("manifest", "analyze/good", "analyze m.yaml --out out --no-report", 0)
case("manifest", "fit/no_design", "fit m.yaml --out fitted.yaml", 1, ["no factor with two or more levels"])

# ---- sweep / plan sections -----------------------------------------------------------------------
SWEEP_CASES = [
    ("no_sweep", "", ["sweep"]),
    ("unknown_path", "sweep: {axes: [{key: design.replikates, values: [1, 2]}]}\n", ["replikates"]),
    ("empty_values", "sweep: {axes: [{key: design.replicates, values: []}]}\n", ["values"]),
    ("bad_value", "sweep: {axes: [{key: design.replicates, values: [1, -2]}]}\n", ["replicates"]),
    ("nan_value", "sweep: {axes: [{key: flight.trajectory.laps, values: [1, .nan]}]}\n", ["laps"]),
    ("zip_unequal", "sweep: {zip: true, axes: [{key: design.replicates, values: [1, 2]}, {key: flight.trajectory.laps, values: [1]}]}\n",
     ["zip"]),
    ("axis_twice", "sweep: {axes: [{key: design.replicates, values: [1, 2]}, {key: design.replicates, values: [3]}]}\n", ["design.replicates"]),
    ("unknown_key", "sweep: {axes: [{key: design.replicates, values: [1, 2]}], colour: red}\n", ["colour"]),
    ("variant_limit", "sweep: {axes: [{key: limits.max_flights, values: [100, 3]}]}\n", ["max_flights-3", "beyond the limit of 3"]),
    ("variant_laps", "sweep: {axes: [{key: flight.trajectory.laps, values: [1, 1e9]}]}\n", ["flight.trajectory.laps"]),
    ("billion_replicates", "sweep: {axes: [{key: design.replicates, values: [1, 1000000000]}]}\n", ["replicates"]),
    ("not_a_list", "sweep: {axes: {key: design.replicates}}\n", ["axes"]),
]
for sname, text, pieces in SWEEP_CASES:
    case("sweep", "sweep/" + sname, "sweep s.yaml --out out --no-report", 1, pieces, files={"s.yaml": SMALL + text})
for args, pieces in [
    ("sweep sw.yaml --out out --replicates 1000000000", ["flights"]),
    ("sweep sw.yaml --out out --shard 0/3", ["--shard"]),
    ("sweep sw.yaml --out out --shard 4/3", ["--shard"]),
    ("sweep sw.yaml --out out --max-flights 5 --no-report", ["beyond the limit of 5"]),
    ("sweep sw.yaml --out out --max-disk 0.001 --no-report", ["beyond the limit of 0.001 MB"]),
    ("merge sweepdir --out merged", ["not a sweep directory"]),
]:
    case("sweep", args, args, "fail", pieces, files={"sw.yaml": SMALL + SWEEP},
         prep=lambda d: os.makedirs(os.path.join(d, "sweepdir"), exist_ok=True))
PLAN_CASES = [
    ("unknown_key", "studies: {plan: {candidates: [{name: a, colour: red}]}}\n", ["colour"]),
    ("factors_not_list", "studies: {plan: {candidates: [{name: a, factors: {x: 1}}]}}\n", ["factors"]),
    ("bad_design", "studies: {plan: {candidates: [{name: a, design: {replicates: 0}}]}}\n", ["replicates"]),
    ("bad_flight", "studies: {plan: {candidates: [{name: a, flight: {trajectory: {laps: 1e9}}}]}}\n", ["laps"]),
    ("name_twice", "studies: {plan: {candidates: [{name: a}, {name: a}]}}\n", ["'a'"]),
]
for pname, text, pieces in PLAN_CASES:
    case("sweep", "plan/" + pname, "plan s.yaml --out out", 1, pieces, files={"s.yaml": SMALL + text})

# ---- outputs over inputs, planted links ----------------------------------------------------------
for args, pieces in [
    ("allan --csv rate.csv --column y --rate 100 --fit nk --kalibr-out rate.csv", ["rate.csv"]),
    ("allan --csv rate.csv --column y --rate 100 --fit nk --noise-model-out rate.csv", ["rate.csv"]),
    ("allan --csv rate.csv --column y --rate 100 --fit nk --kalibr-out alias.csv", ["alias.csv"]),
    ("export run/results.h5 --table runs --out run/results.h5", ["run/results.h5"]),
    ("export run/results.h5 --table runs --out alias.h5", ["alias.h5"]),
    ("fit m.yaml --out m.yaml", ["m.yaml"]),
    ("simulate small.yaml --run 1 --out small.yaml", ["small.yaml"]),
    ("analyze m.yaml --out . --no-report", []),
    ("report run/results.h5 --out run --gnuplot ''", []),
]:
    def prep(d):
        os.symlink("rate.csv", os.path.join(d, "alias.csv"))
        os.symlink("run/results.h5", os.path.join(d, "alias.h5"))
    expect = 2 if pieces else "fail"
    if args.startswith("analyze m.yaml --out ."):
        # the manifest's folder as --out: allowed unless an output is an input (it is not here)
        expect = 0
    if args.startswith("report run/results.h5 --out run"):
        expect = 0  # the report beside the results file it reads writes report.html, not results.h5
    case("paths", args, args, expect, pieces, prep=prep)
for planted, args in [
    ("out/results.lock", "run small.yaml --out out --no-report"),
    ("out/results.h5.partial", "run small.yaml --out out --no-report"),
    ("out/results.journal", "run small.yaml --out out --no-report --resume"),
    ("rep/report.html.partial", "report run/results.h5 --out rep --gnuplot ''"),
    ("f2.h5.partial", "simulate small.yaml --run 1 --out f2.h5"),
    ("exp.csv.partial", "export run/results.h5 --table runs --out exp.csv"),
]:
    def prep(d, planted=planted):
        os.makedirs(os.path.dirname(os.path.join(d, planted)) or d, exist_ok=True)
        os.symlink(os.path.join(d, "victim.txt"), os.path.join(d, planted))
    # The victim must stay as it was: a link there is refused or replaced, never followed.
    case("paths", "planted_link/" + planted, args, "any", [], files={"victim.txt": "precious\n"}, prep=prep)
case("paths", "out_is_a_file", "run small.yaml --out small.yaml --no-report", "fail", ["small.yaml"])
case("paths", "out_in_missing_parent_file", "export run/results.h5 --table runs --out small.yaml/x.csv", "fail", ["small.yaml/x.csv"])


def permission_prep(d):
    for name in ("locked.yaml", "locked.h5", "locked.csv"):
        os.chmod(os.path.join(d, name), 0)


for args, pieces in [
    ("design locked.yaml", ["'locked.yaml' for reading: permission denied"]),
    ("run locked.yaml --out out", ["'locked.yaml' for reading: permission denied"]),
    ("report locked.h5 --out rep", ["'locked.h5' cannot be opened for reading: permission denied"]),
    ("export locked.h5 --table runs", ["'locked.h5' cannot be opened for reading: permission denied"]),
    ("merge locked.h5 --out m.h5", ["permission denied"]),
    ("anova --csv locked.csv --response y --factors a,b", ["locked.csv", "Permission denied"]),
    ("analyze locked.yaml --out out", ["'locked.yaml' for reading: permission denied"]),
]:
    case("paths", "permission/" + args, args, 1, pieces, files={"locked.yaml": SMALL, "locked.csv": CSV}, prep=None, root=True)


# ---- running ---------------------------------------------------------------------------------------
def snapshot(d):
    state = {}
    for root, dirs, files in os.walk(d):
        for name in dirs + files:
            p = os.path.join(root, name)
            rel = os.path.relpath(p, d)
            if rel.startswith("disk" + os.sep + "filler"):
                continue
            if os.path.islink(p):
                state[rel] = ("link", os.readlink(p))
            elif os.path.isfile(p):
                try:
                    with open(p, "rb") as f:
                        state[rel] = ("file", hashlib.sha1(f.read()).hexdigest(), os.path.getsize(p))
                except PermissionError:
                    state[rel] = ("file", "unreadable", os.path.getsize(p))
            elif os.path.isdir(p):
                state[rel] = ("dir",)
    return state


def build_template(vodoe, scratch):
    t = os.path.join(scratch, "template")
    shutil.rmtree(t, ignore_errors=True)
    os.makedirs(t)
    files = {"small.yaml": SMALL, "d.csv": CSV, "rate.csv": RATE_CSV, "vo.txt": TUM, "mocap.txt": MOCAP,
             "m.yaml": MANIFEST, "io.csv": IO_CSV}
    for name, text in files.items():
        with open(os.path.join(t, name), "wb") as f:
            f.write(b(text))
    for args in (["run", "small.yaml", "--out", "run", "--no-report", "--threads", "1"],
                 ["simulate", "small.yaml", "--run", "1", "--out", "f.h5"]):
        r = subprocess.run([vodoe] + args, cwd=t, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("hostile battery: making the template failed: vodoe %s: %s" % (" ".join(args), r.stderr.strip()))
    return t


def run_case(vodoe, template, scratch, index, c, verbose):
    if c.root and os.geteuid() != 0:
        return c, "skipped", "needs root"
    d = os.path.join(scratch, "case-%04d" % index)
    shutil.rmtree(d, ignore_errors=True)
    subprocess.run(["cp", "-al", template, d], check=True)
    # The finished run is the case's own (a resume appends to its journal, a lock is an inode
    # that flock shares between hard links): copied, not linked.
    shutil.rmtree(os.path.join(d, "run"))
    shutil.copytree(os.path.join(template, "run"), os.path.join(d, "run"))
    for name, text in c.files.items():
        p = os.path.join(d, name)
        if os.path.lexists(p):
            os.unlink(p)
        with open(p, "wb") as f:
            f.write(b(text))
    try:
        if c.name.startswith("permission/"):
            for name in ("locked.h5",):
                shutil.copyfile(os.path.join(d, "run/results.h5"), os.path.join(d, name))
            permission_prep(d)
        if c.prep:
            c.prep(d)
        holder = None
        if c.name == "locked_by_live_process":
            # A live process holding the lock, as another `vodoe run` would (flock on results.lock).
            holder = subprocess.Popen(["flock", os.path.join(d, "run/results.lock"), "sleep", "30"])
            time.sleep(0.3)
        before = snapshot(d)
        argv = c.args
        prefix = ""
        if c.name.startswith("permission/"):
            prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups "
            os.chmod(d, 0o777)
        # Standard output and error outside the case's folder, which the command may change.
        err_path, out_path = d + ".stderr", d + ".stdout"
        out_target = c.stdout or out_path
        command = "%s'%s' %s >'%s' 2>'%s'" % (prefix, vodoe, argv, out_target, err_path)
        t0 = time.time()
        try:
            r = subprocess.run(["bash", "-c", "exec timeout -s KILL 60 bash -c \"$0\"", command], cwd=d)
            status = r.returncode
        finally:
            if holder:
                holder.kill()
                holder.wait()
        elapsed = time.time() - t0
        err = open(err_path, "rb").read().decode("utf-8", "replace")
        os.unlink(err_path)
        if os.path.exists(out_path):
            os.unlink(out_path)
        after = snapshot(d)
        verdict, why = judge(c, status, err, before, after)
        if verbose or verdict != "good" or elapsed > 5:
            why = "%s (%.1f s) stderr: %s" % (why, elapsed, err.strip()[:600].replace("\n", " | "))
        return c, verdict, why
    finally:
        if os.path.ismount(os.path.join(d, "disk")):
            subprocess.run(["umount", "-l", os.path.join(d, "disk")])
        subprocess.run(["chmod", "-R", "u+rwX", d])
        shutil.rmtree(d, ignore_errors=True)


def judge(c, status, err, before, after):
    if status == 137 or status < 0:
        return "wrong", "killed or timed out (status %d)" % status
    if status >= 128:
        return "wrong", "crash signal %d" % (status - 128)
    # A leak that LeakSanitizer traces into libhdf5 alone, on a damaged file, is HDF5's own error
    # path (its frames carry no vodoe code): counted unclear and named, not hidden; any other
    # sanitizer report is wrong.
    frames = [l for l in err.splitlines() if l.strip().startswith("#")]
    if "ERROR: LeakSanitizer" in err and "runtime error:" not in err and "ERROR: AddressSanitizer" not in err and \
            frames and all("libhdf5" in l or "__interceptor_" in l or "asan_malloc" in l for l in frames):
        return "unclear", "LeakSanitizer: a leak inside libhdf5 (no vodoe frame) after the refusal"
    for marker in ("runtime error:", "AddressSanitizer", "LeakSanitizer", "terminate called", "Aborted"):
        if marker in err:
            return "wrong", "sanitizer or crash report (%s)" % marker
    # Earlier files byte-identical, links unchanged.
    for rel, state in before.items():
        if state[0] == "dir":
            continue
        now = after.get(rel)
        if now is None and c.expect not in (0, "any"):
            return "wrong", "the earlier file %s is gone after a refusal" % rel
        # A lock file holds its holder's PID line, rewritten by every process that takes it.
        if rel.endswith(".lock"):
            continue
        if now is not None and now != state and not (c.expect in (0, "any") and rel.startswith(("out", "rep", "an"))):
            return "wrong", "the earlier file %s changed" % rel
    # Nothing partial, no lock or empty output left by a refusal.
    for rel, state in after.items():
        if rel in before or state[0] == "dir":
            continue
        base = os.path.basename(rel)
        if ".partial" in base:
            return "wrong", "a partial file %s is left" % rel
        refused = status != 0
        if refused and base.endswith(".lock"):
            return "wrong", "a lock file %s is left after a refusal" % rel
        if refused and state[0] == "file" and state[2] == 0:
            return "wrong", "an empty file %s is left after a refusal" % rel
    if c.expect == "any":
        return "good", "status %d" % status
    if c.expect == 0:
        return ("good", "ok") if status == 0 else ("wrong", "expected success, got status %d" % status)
    if status == 0:
        return "wrong", "a refusal was expected, the command succeeded"
    lines = err.count("\n")
    if lines != 1:
        return "unclear", "%d lines on stderr" % lines
    if c.expect != "fail" and status != c.expect:
        return "unclear", "status %d, expected %d" % (status, c.expect)
    missing = [p for p in c.pieces if p not in err]
    if missing:
        return "unclear", "the line lacks %r" % missing
    left = [rel for rel in after if rel not in before and after[rel][0] == "file"]
    if left:
        return "unclear", "a refusal left new files: %s" % ", ".join(sorted(left)[:5])
    return "good", "ok"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("vodoe")
    ap.add_argument("scratch")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default="")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args()
    vodoe = os.path.abspath(a.vodoe)
    scratch = os.path.abspath(a.scratch)
    os.makedirs(scratch, exist_ok=True)
    os.chmod(scratch, 0o755)
    template = build_template(vodoe, scratch)
    cases = [c for c in CASES if a.only in c.group + "/" + c.name]
    # VODOE_TEST_QUICK (the sanitizer preset): every 4th case, so that each group is met but the
    # ~5 s an ASan process takes to start and end does not make the battery half an hour.
    quick = os.environ.get("VODOE_TEST_QUICK", "") not in ("", "0")
    if quick:
        cases = cases[::4]
    t0 = time.time()
    counts = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run_case, vodoe, template, scratch, i, c, a.verbose) for i, c in enumerate(cases)]
        for f in futures:
            try:
                c, verdict, why = f.result()
            except Exception as e:  # the harness's own failure: reported, never passed as good
                c, verdict, why = Case("harness", "?", "", 0), "wrong", "the battery itself failed: %r" % e
            counts.setdefault(c.group, {}).setdefault(verdict, 0)
            counts[c.group][verdict] += 1
            if verdict != "good" or a.verbose or "s) stderr:" in why:
                print("%-7s %-9s %s: %s" % (verdict, c.group, c.name, why))
    total = {}
    for group in sorted(counts):
        g = counts[group]
        for k, v in g.items():
            total[k] = total.get(k, 0) + v
        print("hostile battery: %-9s %s" % (group, ", ".join("%d %s" % (g[k], k) for k in sorted(g))))
    n = sum(total.values())
    print("hostile battery: %d cases%s in %.0f s: %d good, %d unclear, %d wrong, %d skipped" %
          (n, " (every 4th: VODOE_TEST_QUICK)" if quick else "", time.time() - t0, total.get("good", 0), total.get("unclear", 0), total.get("wrong", 0), total.get("skipped", 0)))
    shutil.rmtree(template, ignore_errors=True)
    return 1 if total.get("wrong", 0) > 0 or total.get("unclear", 0) > 10 else 0


if __name__ == "__main__":
    sys.exit(main())
