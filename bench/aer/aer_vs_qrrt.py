"""Qiskit Aer against qrrt on the same Grover problems: time per iterate, agreement with the
closed form sin^2((2k+1) theta), a Markdown table and an SVG plot. Run through bench/aer/run.

Aer runs the standard Grover circuit: H on every qubit, then k times the phase oracle and the
diffusion H^n X^n MCZ X^n H^n (statevector method, fusion on, all cores). Two honest oracle
formulations are timed and the faster one is reported per n:
  * mcz: per marked basis state, X on its zero bits, one multi-controlled Z, X again;
  * diagonal: one n-qubit diagonal gate with -1 on the marked states (Aer applies it natively;
    timed up to n = 20, since its 2^n-entry list is built in Python).
Time per iterate is (t(K2) - t(K1)) / (K2 - K1) of Aer's own experiment time, which removes
the fixed cost of the first H layer and of the measurement. qrrt's is `iterate_seconds / k`
of `qrrt grover --json` (one thread, the k iterates alone). Repetitions are interleaved
(Aer double, Aer single, qrrt, then again) and medians reported.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

from qiskit import QuantumCircuit, transpile
from qiskit.circuit.library import DiagonalGate, ZGate
from qiskit_aer import AerSimulator


def marked_states(n, m):
    # m distinct basis states, spread over the register (the choice does not change P).
    step = max(1, (1 << n) // m)
    return [(i * step + 1) % (1 << n) for i in range(m)]


def mcz(qc, n):
    qc.append(ZGate().control(n - 1), list(range(n)))


def oracle_mcz(qc, n, marked):
    for x in marked:
        zeros = [q for q in range(n) if not (x >> q) & 1]
        if zeros:
            qc.x(zeros)
        mcz(qc, n)
        if zeros:
            qc.x(zeros)


def oracle_diagonal(n, marked):
    diag = [1.0] * (1 << n)
    for x in marked:
        diag[x] = -1.0
    return DiagonalGate(diag)


def grover_circuit(n, marked, k, formulation, measure):
    qc = QuantumCircuit(n, 1 if measure else 0)
    qc.h(range(n))
    diag = oracle_diagonal(n, marked) if formulation == "diagonal" else None
    for _ in range(k):
        if diag is not None:
            qc.append(diag, list(range(n)))
        else:
            oracle_mcz(qc, n, marked)
        qc.h(range(n))
        qc.x(range(n))
        mcz(qc, n)
        qc.x(range(n))
        qc.h(range(n))
    if measure:
        qc.measure(0, 0)
    return qc


def aer_time(sim, n, marked, k, formulation):
    """Aer's experiment time (seconds) for k iterates, after transpiling (not timed)."""
    qc = transpile(grover_circuit(n, marked, k, formulation, True), sim, optimization_level=0)
    result = sim.run(qc, shots=1).result()
    return float(result.results[0].time_taken)


def aer_probability(sim, n, marked, k, formulation):
    qc = grover_circuit(n, marked, k, formulation, False)
    qc.save_probabilities()
    qc = transpile(qc, sim, optimization_level=0)
    probs = sim.run(qc, shots=1).result().data(0)["probabilities"]
    return float(sum(probs[x] for x in marked))


def theory(n, m, k):
    theta = math.asin(math.sqrt(m / (1 << n)))
    return math.sin((2 * k + 1) * theta) ** 2


def qrrt_grover(qrrt, n, m, k):
    out = subprocess.run(
        [qrrt, "grover", "--qubits", str(n), "--marked", str(m), "--iterations", str(k), "--shots", "0", "--json"],
        check=True, capture_output=True, text=True,
    )
    return json.loads(out.stdout)


def iterates_for(n, quick):
    """(K1, K2): the difference must dwarf Aer's per-run jitter (about a millisecond)."""
    if n <= 12:
        return 20, 220
    if n <= 16:
        return 10, 60
    if n <= 20:
        return 2, 10
    return 1, 4


# The diagonal oracle needs a 2^n-entry list built in Python; above this it is not timed.
DIAGONAL_UP_TO = 20


def svg_plot(rows, path):
    """A log-scale plot of ms per iterate against n, drawn by hand (no plotting library)."""
    w, h, ml, mr, mt, mb = 720, 440, 70, 20, 40, 50
    series = [
        ("Aer double (faster oracle)", "aer_double_ms", "#1e88e5"),
        ("Aer single (faster oracle)", "aer_single_ms", "#d81b60"),
        ("qrrt f32, one thread", "qrrt_ms", "#00897b"),
    ]
    vals = [r[key] for r in rows for _, key, _ in series if r.get(key) and r[key] > 0]
    lo, hi = math.floor(math.log10(min(vals))), math.ceil(math.log10(max(vals)))
    hi = max(hi, lo + 1)
    ns = [r["n"] for r in rows]
    n0, n1 = min(ns), max(ns)
    n1 = max(n1, n0 + 1)

    def x(n):
        return ml + (n - n0) / (n1 - n0) * (w - ml - mr)

    def y(v):
        return mt + (hi - math.log10(v)) / (hi - lo) * (h - mt - mb)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<text x="{w / 2}" y="24" text-anchor="middle" font-size="18">Grover: ms per iterate against n</text>']
    for e in range(lo, hi + 1):
        parts.append(f'<line x1="{ml}" y1="{y(10 ** e):.1f}" x2="{w - mr}" y2="{y(10 ** e):.1f}" stroke="#ddd"/>')
        parts.append(f'<text x="{ml - 6}" y="{y(10 ** e) + 4:.1f}" text-anchor="end" font-size="12">1e{e}</text>')
    for n in ns:
        parts.append(f'<text x="{x(n):.1f}" y="{h - mb + 18}" text-anchor="middle" font-size="12">{n}</text>')
    parts.append(f'<text x="{w / 2}" y="{h - 10}" text-anchor="middle" font-size="13">qubits n</text>')
    parts.append(f'<text x="16" y="{h / 2}" text-anchor="middle" font-size="13" transform="rotate(-90 16 {h / 2})">ms per iterate</text>')
    for i, (label, key, color) in enumerate(series):
        pts = [(x(r["n"]), y(r[key])) for r in rows if r.get(key) and r[key] > 0]
        if not pts:
            continue
        parts.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>'
                     % (color, " ".join(f"{a:.1f},{b:.1f}" for a, b in pts)))
        parts += [f'<circle cx="{a:.1f}" cy="{b:.1f}" r="3" fill="{color}"/>' for a, b in pts]
        parts.append(f'<line x1="{ml + 12}" y1="{mt + 12 + 18 * i}" x2="{ml + 32}" y2="{mt + 12 + 18 * i}" stroke="{color}" stroke-width="2"/>')
        parts.append(f'<text x="{ml + 38}" y="{mt + 16 + 18 * i}" font-size="12">{label}</text>')
    parts.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(parts))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qrrt", required=True)
    ap.add_argument("--quick", action="store_true", help="n = 10, 12; one repetition")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "out"))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--single-up-to", type=int, default=22, help="largest n timed in single precision")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    problems = [(10, 1), (12, 1)] if args.quick else [(12, 1), (16, 5), (20, 1), (20, 5), (22, 5), (24, 1)]
    reps = 1 if args.quick else max(3, args.reps)
    sims = {p: AerSimulator(method="statevector", precision=p, fusion_enable=True) for p in ("double", "single")}
    threads = os.cpu_count()
    rows, ok = [], True
    started = time.time()
    for n, m in problems:
        marked = marked_states(n, m)
        k1, k2 = iterates_for(n, args.quick)
        timings = {key: [] for key in ("double-mcz", "double-diagonal", "single-mcz", "single-diagonal", "qrrt")}
        for _ in range(reps):
            for prec in ("double", "single"):
                if prec == "single" and n > args.single_up_to:
                    continue
                for form in ("mcz", "diagonal"):
                    if form == "diagonal" and n > DIAGONAL_UP_TO:
                        continue
                    t1 = aer_time(sims[prec], n, marked, k1, form)
                    t2 = aer_time(sims[prec], n, marked, k2, form)
                    timings[f"{prec}-{form}"].append((t2 - t1) / (k2 - k1))
            rep = qrrt_grover(args.qrrt, n, m, k2)
            timings["qrrt"].append(rep["iterate_seconds"] / k2)
        med = {key: statistics.median(v) for key, v in timings.items() if v}
        best = {p: min((med[f"{p}-{f}"], f) for f in ("mcz", "diagonal") if f"{p}-{f}" in med)
                if f"{p}-mcz" in med else None for p in ("double", "single")}
        row = {
            "n": n, "m": m, "k_timed": [k1, k2],
            "aer_double_ms": best["double"][0] * 1e3, "aer_double_oracle": best["double"][1],
            "aer_single_ms": best["single"][0] * 1e3 if best["single"] else None,
            "aer_single_oracle": best["single"][1] if best["single"] else None,
            "qrrt_ms": med["qrrt"] * 1e3,
            "medians_ms": {key: v * 1e3 for key, v in med.items()},
        }
        row["aer_double_over_qrrt"] = row["aer_double_ms"] / row["qrrt_ms"]
        # Agreement with sin^2((2k+1) theta) at the optimal k, where the state is small enough
        # to copy out of Aer (n <= 16); qrrt at every n.
        k_opt = int(math.floor(math.pi / 4 * math.sqrt((1 << n) / m)))
        exact = theory(n, m, k_opt)
        q = qrrt_grover(args.qrrt, n, m, k_opt)
        row["k_optimal"] = k_opt
        row["p_theory"] = exact
        row["qrrt_p_error"] = abs(q["p_statevector"] - exact)
        ok &= row["qrrt_p_error"] <= 1e-5 and q["p_statevector"] <= 1.0
        if n <= 16:
            for prec, tol in (("double", 1e-9), ("single", 1e-4)):
                err = abs(aer_probability(sims[prec], n, marked, k_opt, best["double"][1]) - exact)
                row[f"aer_{prec}_p_error"] = err
                ok &= err <= tol
        rows.append(row)
        print(f"n={n} m={m}: Aer double {row['aer_double_ms']:.4f} ms ({row['aer_double_oracle']}), "
              f"single {row['aer_single_ms'] if row['aer_single_ms'] is None else round(row['aer_single_ms'], 4)} ms, "
              f"qrrt {row['qrrt_ms']:.4f} ms, ratio {row['aer_double_over_qrrt']:.0f}; "
              f"qrrt |dP| {row['qrrt_p_error']:.1e}", file=sys.stderr, flush=True)
    import qiskit
    import qiskit_aer
    meta = {
        "qiskit": qiskit.__version__, "qiskit_aer": qiskit_aer.__version__, "cpu_count": threads,
        "reps": reps, "seconds": time.time() - started, "agreement": ok,
    }
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"meta": meta, "rows": rows}, f, indent=1)
    lines = [
        f"Qiskit {meta['qiskit']}, Qiskit Aer {meta['qiskit_aer']} (statevector, fusion on, {threads} threads) "
        f"against qrrt (f32, one thread); medians of {reps} interleaved repetitions.",
        "",
        "| n | m | Aer double, ms per iterate (oracle) | Aer single | qrrt, ms per iterate | Aer double / qrrt | qrrt abs(dP) at k_opt |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        single = "-" if r["aer_single_ms"] is None else f"{r['aer_single_ms']:.3f} ({r['aer_single_oracle']})"
        lines.append(f"| {r['n']} | {r['m']} | {r['aer_double_ms']:.3f} ({r['aer_double_oracle']}) | {single} | "
                     f"{r['qrrt_ms']:.4f} | {r['aer_double_over_qrrt']:.0f} | {r['qrrt_p_error']:.1e} |")
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    svg_plot(rows, os.path.join(args.out, "aer_vs_qrrt.svg"))
    print("\n".join(lines))
    print(f"agreement with sin^2((2k+1) theta): {'ok' if ok else 'FAILED'}; wrote {args.out}/results.md, results.json, aer_vs_qrrt.svg")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
