# Regression gate of .ci/run: `uneven check build/ci-bench --thresholds results/thresholds/ci.yaml`
# on `uneven bench scenes/ci.yaml`. Non-timing metrics only (timings are printed, not gated).
# Set at the committed baseline (results/baselines/ci/summary.csv) with the tolerance stated on
# each line; tighten freely, loosen only with a justification in the issue note.
# Variants since the Reeds-Shepp default: full = the former `reverse` (identical rows), forward =
# the former `full` (identical rows), flat = the ablation on Reeds-Shepp curves (new baseline).
error: {max: 0}                      # baseline 0: no unexpected errors, for every variant
timeout: {max: 0}                    # baseline 0: budgets are iteration counts, the clock is a safety net
pairs: {min: 20}                     # every pair produced a row
variants:
  full:
    success_rate: {min: 0.95}        # baseline 1.00 (20/20); one pair of slack
    plan_success_rate: {min: 0.95}   # baseline 1.00
    kappa_mean: {max: 0.51}          # baseline 0.490 1/m; +4 %
    tracking_error_mean_m: {max: 0.005}  # baseline 0.0018 m (the robot tracks the reverse stretches too)
    max_rel_violation_max: {max: 0.02}   # CONTRACT.md 8: ok means <= 0.02
    tracking_diverged: {max: 0}      # baseline 0
  flat:
    success_rate: {max: 0.65}        # baseline 0.45 (0.50 before 1458809): the ablation must keep showing what the terrain model buys
    tracking_error_mean_m: {min: 0.002}  # baseline 0.0021 m since 1458809 (0.0033 before), 1.2x the full model's [1.05, 1.38]; thin margin, see issue 16's note
  forward:
    success_rate: {min: 0.85}        # baseline 0.90 (18/20: two pairs need reversing); one pair of slack
    plan_success_rate: {min: 0.85}   # baseline 0.90
    kappa_mean: {max: 0.54}          # baseline 0.510 1/m; +6 %
    tracking_error_mean_m: {max: 0.005}  # baseline 0.0012 m
    max_rel_violation_max: {max: 0.02}   # CONTRACT.md 8: ok means <= 0.02
    tracking_diverged: {max: 0}      # baseline 0
