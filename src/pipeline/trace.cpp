#include "pipeline/trace.h"

#include "common/check.h"

namespace pointing::pipeline {

TraceWriter::TraceWriter(const std::filesystem::path& path) : path_(path), out_(path) {
  if (!out_) throw FileError(path.string(), "", "cannot open the trace file for writing");
  out_ << "frame,time_s,phase,ll_non_gesture,ll_move_to,ll_point_to,pointing_hand,estimator,"
          "origin_x,origin_y,origin_z,direction_x,direction_y,direction_z,task,target,angle_deg,"
          "confidence,floor_x,floor_y,floor_z,screen,u,v,events\n";
  out_.precision(9);
}

void TraceWriter::Write(const RecognizedFrame& f) {
  auto vec = [&](const std::optional<Eigen::Vector3d>& v) {
    if (v) {
      out_ << ',' << v->x() << ',' << v->y() << ',' << v->z();
    } else {
      out_ << ",,,";
    }
  };
  out_ << f.frame << ',' << f.time_s << ',' << dataset::ToString(f.estimate.phase);
  if (f.estimate.log_likelihoods) {
    for (double ll : *f.estimate.log_likelihoods) out_ << ',' << ll;
  } else {
    out_ << ",,,";
  }
  out_ << ',' << dataset::ToString(f.pointing_hand) << ',' << f.estimator_used;
  vec(f.ray_camera ? std::optional(f.ray_camera->origin) : std::nullopt);
  vec(f.ray_camera ? std::optional(f.ray_camera->direction) : std::nullopt);
  if (f.task) {
    const auto* target = f.task->target();
    out_ << ',' << dataset::ToString(f.task->task) << ',' << (target ? target->id : "") << ',';
    if (target) out_ << target->angle_deg;
    out_ << ',';
    if (target) out_ << f.task->confidence;
    vec(f.task->floor_point_camera);
    if (f.task->cursor) {
      out_ << ',' << f.task->cursor->screen << ',' << f.task->cursor->u << ',' << f.task->cursor->v;
    } else {
      out_ << ",,,";
    }
  } else {
    out_ << ",,,,,,,,,,";
  }
  out_ << ',';
  for (std::size_t i = 0; i < f.events.size(); ++i) out_ << (i ? " " : "") << f.events[i].type();
  out_ << '\n';
  if (!out_) throw FileError(path_.string(), "", "write failed");
}

}  // namespace pointing::pipeline
