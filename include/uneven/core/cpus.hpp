#pragma once
/// How many threads `--jobs 0` means (CONTRACT.md section 12).

namespace uneven {

/// The CPUs this process may use: SLURM_CPUS_PER_TASK when set (a Slurm allocation), else the
/// CPU affinity mask (taskset, cgroups cpusets), else the hardware count; at least 1.
int usable_cpus();

/// `jobs` when positive, else usable_cpus().
inline int resolve_jobs(int jobs) { return jobs > 0 ? jobs : usable_cpus(); }

}  // namespace uneven
