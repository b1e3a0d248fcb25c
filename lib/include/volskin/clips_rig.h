// One rig for several clips (`bake --format rig --animation all`): every clip
// is baked by bake() into its own folder (its volume.csv there, as for other
// formats), and their corrections go into one .glb beside those folders, in
// which each clip plays corrected, driven by its own weights channels.
//
//   ClipsRig rig(ch, options);            // options.output_dir: where the rig goes
//   for each clip: bake(ch, rig.options_for(options, clip_spec, folder));
//   rig.finish();                         // writes output_dir/<input stem>.glb
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "volskin/bake.h"

namespace volskin {

class ClipsRig {
public:
  /// `o.output_dir` is the folder of the rig (and, below it, of the clips'
  /// folders). Throws OutputError when the rig's file exists and not o.force.
  /// `ch` must carry its input document and outlive the ClipsRig.
  ClipsRig(const Character& ch, const BakeOptions& o);
  ~ClipsRig();
  ClipsRig(const ClipsRig&) = delete;
  ClipsRig& operator=(const ClipsRig&) = delete;

  /// `o` for the bake of clip `clip` (BakeOptions::animation) into
  /// o.output_dir / `folder`: its frames' corrections go into the rig (the
  /// clip is recorded with `folder`, where diff finds its report).
  BakeOptions options_for(BakeOptions o, const std::string& clip, const std::string& folder);

  /// Writes the rig (atomically) once every clip is baked; returns its path.
  std::string finish();
  /// The rig's notes (images not embedded, animations kept uncorrected).
  std::vector<std::string> warnings() const;
  /// The rig's path.
  const std::string& path() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
