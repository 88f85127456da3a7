#!/usr/bin/python3
"""The loop a user writes around an own identification code: every flight of a flight file of
`vodoe simulate --all-runs` identified with the numpy PO-MOESP of numpy_pomoesp.py, the models
collected into one MODELS.json (format "vodoe-models", README "Score models identified by any
tool"), which `vodoe score FLIGHTS.h5 MODELS.json` compares with the truth the file holds:

    vodoe simulate scenario.yaml --all-runs --replicates 50 --out flights.h5
    python3 examples/ident/score_offline.py flights.h5 models.json --order 3 --block-rows 10 --jobs 2
    vodoe score flights.h5 models.json --format csv

Per flight (an HDF5 group with attribute `flight`, e.g. "c0-r3"): u = /GROUP/vo/position (input
vo_position) or /GROUP/vo/truth (true_position), y = /GROUP/vo/error, all T x 3 and row-major as
h5py reads them. A flight whose identification raises gets an entry {"flight", "error"}: vodoe
counts it as that flight's failure. Needs python3-numpy, python3-scipy and python3-h5py.
"""
import argparse
import json
import multiprocessing
import os
import sys

# One thread per process, as vodoe runs its commands: a threaded BLAS could change the last bits
# of a result with the machine's load, and the answers of `vodoe run` would differ from these.
for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(name, "1")

import h5py  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy_pomoesp  # noqa: E402

SIGNALS = {"vo_position": "position", "true_position": "truth"}


def identify(job):
    path, group, flight, input_name, order, block_rows = job
    with h5py.File(path, "r") as f:
        u = f[group]["vo"][SIGNALS[input_name]][()]
        y = f[group]["vo"]["error"][()]
    entry = {"flight": flight, "input": input_name}
    try:
        entry.update(numpy_pomoesp.identify(u, y, order, block_rows))
    except Exception as e:  # the flight's failure, as an answer {"error": ...} is in vodoe run
        entry["error"] = f"{type(e).__name__}: {e}"
    return entry


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("flights", help="flight file of vodoe simulate --out F.h5 [--all-runs]")
    p.add_argument("models", help="MODELS.json to write")
    p.add_argument("--method", default="numpy-po-moesp", help="the name the models get")
    p.add_argument("--inputs", default="vo_position", help="comma list of vo_position, true_position")
    p.add_argument("--order", type=int, default=3)
    p.add_argument("--block-rows", type=int, default=10)
    p.add_argument("--jobs", type=int, default=1, help="processes")
    a = p.parse_args()
    inputs = a.inputs.split(",")
    for i in inputs:
        if i not in SIGNALS:
            raise SystemExit(f"--inputs: {i} is not vo_position or true_position")
    jobs = []
    with h5py.File(a.flights, "r") as f:
        if f.attrs.get("format") != "vodoe-flight":
            raise SystemExit(f"{a.flights} is not a vodoe flight file")
        for group in sorted(f.keys()):
            flight = f[group].attrs["flight"]
            for i in inputs:
                jobs.append((a.flights, group, flight, i, a.order, a.block_rows))
    if a.jobs > 1:
        with multiprocessing.Pool(a.jobs) as pool:
            models = pool.map(identify, jobs, chunksize=1)
    else:
        models = [identify(j) for j in jobs]
    tmp = a.models + ".partial"
    with open(tmp, "w") as out:
        json.dump({"format": "vodoe-models", "version": 1, "method": a.method, "models": models}, out)
    os.replace(tmp, a.models)


if __name__ == "__main__":
    main()
