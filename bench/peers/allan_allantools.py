#!/usr/bin/env python3
"""allantools peer of `vodoe allan` as a whole process, timed side by side by allan_whole_process.sh.

Reads column COLUMN of the CSV file with numpy.loadtxt (header line skipped, comma-separated) and
computes allantools.oadev on the octave grid (data_type="freq", taus="octave"), printing one line
per tau as `vodoe allan` prints its table. allantools is not a Debian package: it is imported from
the checkout named by $ALLANTOOLS_PATH (the directory that holds the `allantools` package, e.g. a
`git archive` of github.com/aewallin/allantools), with Debian's numpy and scipy.

Usage: ALLANTOOLS_PATH=/tmp/allantools-src python3 bench/peers/allan_allantools.py FILE.csv COLUMN RATE_HZ
"""
import os
import sys

sys.path.insert(0, os.environ["ALLANTOOLS_PATH"])

import numpy as np  # noqa: E402
import allantools  # noqa: E402


def main():
    path, column, rate = sys.argv[1], sys.argv[2], float(sys.argv[3])
    with open(path) as f:
        header = f.readline().strip().split(",")
    y = np.loadtxt(path, delimiter=",", skiprows=1, usecols=header.index(column))
    taus, devs, errors, ns = allantools.oadev(y, rate=rate, data_type="freq", taus="octave")
    out = [f"allantools {allantools.__version__} oadev of '{column}' in {path}: {y.size} samples at {rate} Hz"]
    out += [f"{t:12.6g} {int(n):10d} {d:14.6e} {e:14.6e}" for t, n, d, e in zip(taus, ns, devs, errors)]
    print("\n".join(out))


if __name__ == "__main__":
    sys.exit(main())
