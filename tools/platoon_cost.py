#!/usr/bin/python3
"""Eq. (6) cost terms of finished runs, summed over the platoon (docs/platoon_leader.md).

    tools/platoon_cost.py SCENARIO.toml RUN_DIR [RUN_DIR ...]

For each run: per vehicle J = alpha*E + beta*sum M(v) + gamma*sum a^2 over the 1 m grid of the
route from the vehicle's start (the first point's M, paid by every plan from standstill, left
out; M(v) = (ds/(v + 0.01) - ds/v_des)^2, paper eq. (6)), E the battery energy to the route end,
plus P_red per red crossing. v and a at each grid point are interpolated in s from the run's
10 Hz time series. The weights are the scenario's [weights] (v_des in km/h).
"""
import csv
import json
import os
import sys
import tomllib


def weights(path):
    with open(path, "rb") as f:
        w = tomllib.load(f)["weights"]
    route_ds = 1.0
    return w["alpha"], w["beta"], w["gamma"], w["red_penalty"], w["v_des_kmh"] / 3.6, route_ds


def vehicle_terms(csv_path, route_end, ds, v_des):
    rows = []
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            rows.append((float(r["s_m"]), float(r["v_mps"]), float(r["a_mps2"]), float(r["energy_wh"])))
    if not rows:
        raise SystemExit(f"{csv_path}: no samples")
    mob = com = 0.0
    s_first = rows[0][0]
    x = (int(s_first // ds) + 2) * ds  # the first grid point after the start point
    j = 0
    while x <= route_end and j + 1 < len(rows):
        while j + 1 < len(rows) and rows[j + 1][0] < x:
            j += 1
        if j + 1 >= len(rows):
            break
        (s0, v0, a0, _), (s1, v1, a1, _) = rows[j], rows[j + 1]
        f = (x - s0) / (s1 - s0) if s1 > s0 else 0.0
        v = v0 + f * (v1 - v0)
        a = a0 + f * (a1 - a0)
        m = ds / (v + 0.01) - ds / v_des
        mob += m * m
        com += a * a
        x += ds
    return rows[-1][3], mob, com


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    alpha, beta, gamma, p_red, v_des, ds = weights(sys.argv[1])
    print(f"{'run':<36} {'sum aE':>10} {'sum bM':>10} {'sum gC':>10} {'reds':>5} {'J (no P_red)':>13} {'E Wh/veh':>9} {'T s/veh':>8}")
    for run in sys.argv[2:]:
        with open(os.path.join(run, "summary.json")) as f:
            summ = json.load(f)
        route_end = summ.get("route_length_m", 2500.0)
        te = tm = tc = 0.0
        reds = 0
        for v in summ["vehicles"]:
            e, m, c = vehicle_terms(os.path.join(run, "timeseries", f"vehicle_{v['index']:02d}.csv"), route_end, ds, v_des)
            te += alpha * e
            tm += beta * m
            tc += gamma * c
            reds += int(v.get("red_crossings", 0))
        p = summ["platoon"]
        print(f"{os.path.basename(run.rstrip('/')):<36} {te:>10.1f} {tm:>10.1f} {tc:>10.1f} {reds:>5d} {te + tm + tc:>13.1f} "
              f"{p['avg_energy_wh']:>9.2f} {p['avg_travel_time_s']:>8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
