#include "uneven/mapping/builder.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <memory>

#include "uneven/core/cpus.hpp"
#include "uneven/core/progress.hpp"
#include "uneven/mapping/plane_fit.hpp"
#include "uneven/mapping/point_index.hpp"

namespace uneven::mapping {

void fit_column(const PlaneFitter& fitter, const GridSpec& spec, int ix, int iy, FitWorkspace& ws,
                CellValue* cells, std::uint8_t* flags) {
  const double x = spec.x_center(ix), y = spec.y_center(iy);
  fitter.gather_column(x, y, ws);
  for (int k = 0; k < spec.nyaw; ++k) {
    const PlaneFit f = fitter.fit(x, y, spec.yaw_center(k), ws);
    cells[k] = {static_cast<float>(f.z), static_cast<float>(f.sigma), static_cast<float>(f.a),
                static_cast<float>(f.b)};
    flags[k] = f.unknown ? kUnknown : kFitted;
  }
}

PoseMap build_pose_map(const std::vector<Point3>& points, const config::MappingConfig& m, int jobs,
                       bool progress, BuildStats* stats) {
  return build_pose_map(points, GridSpec::from_config(m), m, jobs, progress, stats);
}

PoseMap build_pose_map(const std::vector<Point3>& points, const GridSpec& spec,
                       const config::MappingConfig& m, int jobs, bool progress, BuildStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  PoseMap map(spec);
  const PointIndex index(points, fit_bucket_m(m));
  const PlaneFitter fitter(index, m);

  const int threads = resolve_jobs(jobs);
  std::unique_ptr<Progress> bar;
  if (progress) bar = std::make_unique<Progress>("mapping", spec.nx);
  tbb::enumerable_thread_specific<FitWorkspace> workspaces;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(0, spec.nx, [&](int ix) {
      FitWorkspace& ws = workspaces.local();
      for (int iy = 0; iy < spec.ny; ++iy) {
        const std::int64_t i = spec.index(ix, iy, 0);
        fit_column(fitter, spec, ix, iy, ws, &map.cells()[i], &map.flags()[i]);
      }
      if (bar) bar->advance();
    });
  });
  if (bar) bar->finish();
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->threads = threads;
  }
  return map;
}

}  // namespace uneven::mapping
