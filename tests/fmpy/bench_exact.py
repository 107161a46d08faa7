"""The exact plant's accuracy-cost curve and its speed against Exudyn (docs/exact-model.md,
"Speed"), printed as a table: the SMC-2 run's torques (tests/fixtures/smc2-torques.csv, 5 s,
peak w_tip 0.113 m) replayed open loop, undamped, into ExactArm.fmu at several resolutions
through fmpy's FMU2Slave, each against the plant's converged setting (6 shape functions, 16
nodes, 0.1 ms sub-steps); Exudyn at its converged setting and at a coarse one, timed in the same
run. Wall times through fmpy include its per-call overhead (the criterion bench `core/exact arm
step` has the model's own). Run by scripts/bench.sh; not a test."""
import time

import numpy as np

import exudyn_arm
from conftest import FMU_DIR
from test_exact_vs_exudyn import TORQUES, replay_fmu


def main():
    torques = np.loadtxt(TORQUES, delimiter=",", skiprows=2)
    seconds = len(torques) * 0.002
    fmu = str(FMU_DIR / "ExactArm.fmu")

    def timed(f):
        start = time.perf_counter()
        out = f()
        return out, time.perf_counter() - start

    converged, _ = timed(lambda: replay_fmu(fmu, torques, {"n_modes": 6, "n_nodes": 16}, {"max_internal_step": 1e-4}))
    peak = np.abs(converged["w_tip"]).max()
    print(f"exact plant, {seconds:.0f} s of the SMC-2 run (peak w_tip {peak:.4f} m), against its converged setting")
    print(f"{'n_modes':>8} {'n_nodes':>8} {'w_tip error, % of peak':>24} {'wall (fmpy)':>12} {'real-time factor':>17}")
    rows = []
    for n, nodes in [(1, 8), (2, 8), (3, 6), (3, 8), (3, 12), (4, 8), (4, 12), (5, 12), (6, 16)]:
        run, wall = timed(lambda: replay_fmu(fmu, torques, {"n_modes": n, "n_nodes": nodes}))
        error = np.abs(run["w_tip"] - converged["w_tip"]).max() / peak
        rows.append((n, nodes, error, wall))
        print(f"{n:8d} {nodes:8d} {100 * error:24.5f} {wall:11.3f}s {seconds / wall:17.1f}")
    reference, exudyn_wall = timed(lambda: exudyn_arm.replay(torques, elements=16, h=62.5e-6))
    coarse, coarse_wall = timed(lambda: exudyn_arm.replay(torques, elements=8, h=2.5e-4))
    coarse_error = np.abs(coarse["w_tip"] - reference["w_tip"]).max() / peak
    default = [r for r in rows if r[:2] == (3, 8)][0]
    default_vs_exudyn = np.abs(replay_fmu(fmu, torques)["w_tip"] - reference["w_tip"]).max() / peak
    print(f"Exudyn 16 elements, 62.5 us: {exudyn_wall:.2f} s (real-time factor {seconds / exudyn_wall:.2f})")
    print(f"Exudyn 8 elements, 0.25 ms: {coarse_wall:.2f} s, w_tip error {100 * coarse_error:.4f} % of peak against 16 / 62.5 us")
    print(f"exact plant default (3 shape functions, 8 nodes) against Exudyn converged: {100 * default_vs_exudyn:.4f} % of peak;"
          f" {exudyn_wall / default[3]:.0f} x faster than Exudyn converged, {coarse_wall / default[3]:.0f} x faster than its coarse setting")


if __name__ == "__main__":
    main()
