# Regression gate of .ci/run for the four methods (issue 31): `uneven check build/ci-methods
# --thresholds results/thresholds/ci-methods.yaml` on `uneven bench scenes/ci-methods.yaml`.
# Non-timing metrics only (timings are printed, not gated). Every method is deterministic on these
# pairs (two runs: 100 / 100 rows, 0 differing non-timing fields), so the tolerances (one pair of
# slack, about +5 % on means) only absorb a compiler's or a library's rounding. Set at the
# committed baseline results/baselines/ci-methods/summary.csv; a competitor's success is gated
# from below (it must keep producing what it produces), never from above.
error: {max: 0}                      # baseline 0, every variant
timeout: {max: 0}                    # baseline 0
pairs: {min: 20}                     # every pair produced a row
variants:
  proposed:
    success_rate: {min: 0.95}        # baseline 1.00 (20/20)
    kappa_mean: {max: 0.51}          # baseline 0.483 1/m
    tracking_error_mean_m: {max: 0.005}  # baseline 0.0017 m
    max_rel_violation_max: {max: 0.02}   # CONTRACT.md 8: ok means <= 0.02
    tracking_diverged: {max: 0}      # baseline 0
  putn:
    success_rate: {min: 0.40}        # baseline 0.45 (9 ok, 8 infeasible, 3 not_converged)
    no_path: {max: 1}                # baseline 0: PF-RRT* joins every pair here
    kappa_mean: {max: 0.21}          # baseline 0.200 1/m (ok rows)
    tracking_error_mean_m: {max: 0.0025} # baseline 0.0021 m
    tracking_diverged: {max: 0}      # baseline 0
  wang:
    infeasible: {min: 19}            # baseline 20: a trajectory for every pair (none within the limits, as on mountain and desert)
    tracking_error_mean_m: {max: 0.28}   # baseline 0.263 m
    tracking_diverged: {max: 0}      # baseline 0
  krusi:
    success_rate: {min: 0.85}        # baseline 0.90 (18/20; 2 no_path)
    kappa_mean: {max: 0.36}          # baseline 0.342 1/m, of the untimed path
    max_rel_violation_max: {max: 0.02}   # baseline 0: the path's curvature within the limit
  krusi-timed:
    success_rate: {min: 0.80}        # baseline 0.85 (17 ok, 1 infeasible, 2 no_path: the same paths as krusi)
    kappa_mean: {max: 0.33}          # baseline 0.315 1/m, of the timed B-spline (ok rows)
    tracking_error_mean_m: {max: 0.0005} # baseline 0.00043 m
    tracking_diverged: {max: 0}      # baseline 0
