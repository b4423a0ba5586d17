#!/usr/bin/env python3
"""Fails (exit 1) when a comfort verdict got worse between two vbi results folders.

Usage: check-comfort.py REFERENCE/summary.json NEW/summary.json

For every case present in both, compares summary.json "comfort" (docs/results-format.md):
  - the driver's ISO 2631-1 severity (0 not uncomfortable .. 5 extremely uncomfortable),
  - the deck's Setra comfort range (1 maximum comfort .. 4 unacceptable) per probe,
  - the deck's EN 1990 A2.4.3.2 check (within 0.7 m/s^2 -> exceeded).
A case or field missing from either side is reported and not compared. Exit 0 when no
verdict is worse, 1 when one is, 2 on unreadable input.
"""
import json
import sys


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return {c["name"]: c for c in json.load(f)["cases"]}
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"check-comfort: {path}: {e}", file=sys.stderr)
        sys.exit(2)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ref, new = load(argv[1]), load(argv[2])
    worse = []
    for name, c in new.items():
        r = ref.get(name)
        if r is None:
            print(f"check-comfort: case {name} is new; not compared")
            continue
        rc, nc = r.get("comfort", {}), c.get("comfort", {})
        if not rc or not nc:
            print(f"check-comfort: case {name} has no comfort on one side; not compared")
            continue
        ref_driver = {d["vehicle"]: d for d in rc.get("driver", [])}
        for d in nc.get("driver", []):
            rd = ref_driver.get(d["vehicle"])
            if rd and d["severity"] > rd["severity"]:
                worse.append(f"{name}: driver of {d['vehicle']}: '{rd['reaction']}' "
                             f"({rd['weighted_rms_m_s2']:.3f} m/s^2) -> '{d['reaction']}' "
                             f"({d['weighted_rms_m_s2']:.3f} m/s^2)")
        for probe, d in nc.get("deck", {}).items():
            rd = rc.get("deck", {}).get(probe)
            if not rd:
                continue
            if d["setra_range"] > rd["setra_range"]:
                worse.append(f"{name}: deck at {probe}: Setra range {rd['setra_range']} -> "
                             f"{d['setra_range']} (peak {rd['peak_m_s2']:.3f} -> "
                             f"{d['peak_m_s2']:.3f} m/s^2)")
            if rd["en1990_ok"] and not d["en1990_ok"]:
                worse.append(f"{name}: deck at {probe}: now above EN 1990's "
                             f"{d['en1990_limit_m_s2']} m/s^2 (peak {d['peak_m_s2']:.3f} m/s^2)")
    for w in worse:
        print(f"check-comfort: worse: {w}")
    if not worse:
        print("check-comfort: no comfort verdict got worse")
    return 1 if worse else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
