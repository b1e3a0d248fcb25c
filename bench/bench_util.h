// What the benchmark programs share: thread CPU time, min and median of
// repeated measurements, the poses of a character's first clip.
#pragma once

#include <time.h>

#include <algorithm>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"

namespace bench {

inline double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

inline double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Posed frames of `ch`'s first clip at 30 fps (the rest pose when it has
/// none), at most `max_frames` of them.
inline std::vector<volskin::Pose> clip_poses(const volskin::Character& ch, size_t max_frames) {
  const volskin::Clip* clip = ch.clips.empty() ? nullptr : &ch.clips[0];
  std::vector<double> times = clip ? volskin::frame_times(clip->start, clip->end, 30) : std::vector<double>{0.0};
  if (times.size() > max_frames) times.resize(max_frames);
  std::vector<volskin::Pose> frames;
  for (double t : times) {
    volskin::Pose pose = volskin::make_pose(ch);
    volskin::sample_clip(ch, clip, t, pose);
    volskin::evaluate_skeleton(ch, pose);
    frames.push_back(std::move(pose));
  }
  return frames;
}

}  // namespace bench
