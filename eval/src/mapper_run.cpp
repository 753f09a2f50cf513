#include "strata/eval/mapper_run.h"

#include <chrono>

#include "strata/core/peak_memory.h"

namespace strata::eval {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

MapperRun runMapper(const sim::Dataset& d, const MapperOptions& options,
                    const std::function<void(std::size_t, std::size_t)>& progress, EvidenceSource evidence,
                    const std::vector<FaultInjection>& faults) {
  const auto start = std::chrono::steady_clock::now();
  const DatasetAdapter adapter(d, options, evidence, faults);
  Mapper mapper(adapter.mapperOptions(), adapter.firstPose());
  MapperRun run;
  for (std::size_t k = 0; k < adapter.keyframes(); ++k) {
    const KeyframeReport report = mapper.addKeyframe(adapter.keyframe(k));
    run.keyframe_ms.push_back(report.milliseconds);
    run.loop_ms.push_back(report.loop_milliseconds);
    run.loop_backlog.push_back(report.loop_backlog);
    if (progress) progress(k + 1, adapter.keyframes());
  }
  const auto global_start = std::chrono::steady_clock::now();
  run.global = mapper.optimizeGlobal();
  run.global_seconds = since(global_start);
  run.total_seconds = since(start);
  run.peak_rss_mb = peakResidentMegabytes();
  run.poses = mapper.poses();
  run.planes = mapper.planes();
  run.floors = mapper.floors();
  run.scene = mapper.scene();
  run.loops = mapper.loops();
  run.loops_enabled = options.loops.vocabulary != nullptr;
  run.objects = mapper.objects();
  run.landmarks = mapper.landmarks();
  run.warnings = mapper.warnings();
  run.objects_enabled = options.objects.association != ObjectAssociation::None;
  run.min_object_detections = options.objects.min_detections;
  run.room_use = options.rooms.use;
  run.detection_objects.assign(d.detections.size(), -1);
  const std::vector<int> assigned = mapper.detectionObjects();
  const std::vector<std::size_t>& order = adapter.detectionOrder();
  for (std::size_t n = 0; n < assigned.size(); ++n) run.detection_objects[order[n]] = assigned[n];
  return run;
}

}  // namespace strata::eval
