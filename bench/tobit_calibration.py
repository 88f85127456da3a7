#!/usr/bin/env python3
"""Pools the cell-centred calibration of `vodoe power --format json` per response and replicate
count: rejected / analysed over every null source of the response (the README table "Type-I
error of each test on cell-centred thesis data", bench/RESULTS.md sessions 9-11).

    vodoe power SCENARIO --replicates 1,3 --campaigns 100 --responses N_x,N_y,K_x,K_y --format json > p.json
    python3 bench/tobit_calibration.py p.json [LABEL]

Prints one Markdown row: LABEL | N_x r=1 / 3 | ..., each cell "rejected/analysed = rate", and per
response the null source with the highest rate.
"""
import json
import sys


def main():
    with open(sys.argv[1]) as f:
        text = f.read()
    study = json.loads(text[text.index("{"):])
    label = sys.argv[2] if len(sys.argv) > 2 else sys.argv[1]
    cells, worst = [], []
    for response in study["responses"]:
        parts = []
        top = None
        for r in study["replicates"]:
            analysed = rejected = 0
            for source in response["sources"]:
                for point in source["points"]:
                    check = point.get("null_check")
                    if point["replicates"] != r or not check or not check.get("calibration"):
                        continue
                    c = check["calibration"]
                    analysed += c["analysed"] or 0
                    rejected += c["rejected"] or 0
                    if c["analysed"] and (top is None or c["rejected"] / c["analysed"] > top[0]):
                        top = (c["rejected"] / c["analysed"], source["source"], r)
            parts.append(f"{rejected}/{analysed} = {rejected / analysed:.3f}" if analysed else "0/0")
        cells.append(f"{response['response']}: " + " ; ".join(parts))
        if top:
            worst.append(f"{response['response']} {top[1]} r={top[2]} {top[0]:.2f}")
    print(f"| {label} | " + " | ".join(cells) + " |")
    print("  highest: " + ", ".join(worst))


if __name__ == "__main__":
    main()
