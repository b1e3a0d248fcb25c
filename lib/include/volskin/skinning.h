// Base skinning methods: what moves the bind mesh to a frame before the
// volume correction. Every method reproduces a vertex bound to one joint
// exactly; they differ only where weights blend.
#pragma once

namespace volskin {

enum class SkinningMethod {
  Lbs,  // linear blend skinning, glTF's own formula
  Dqs,  // dual quaternion skinning (Kavan et al. 2008), stretch blended linearly first
  Cor,  // optimized centres of rotation (Le & Hodgins 2016), same stretch extension
};

struct SkinningOptions {
  SkinningMethod method = SkinningMethod::Lbs;  // the default: README, "Choosing the default"
  double cor_sigma = 0.1;        // width of the weight similarity kernel (Le & Hodgins: 0.1)
  double cor_subdivision = 0.1;  // subdivide triangles until corner weights differ by less than this
  // Slide each centre along the bone (the line through its vertex's two main
  // joints' bind positions) to the vertex's own level: behind a knee the band
  // of similar weights lies at another height than the vertex, and centres off
  // its level fold the thin triangles there (README, Shape).
  bool cor_slide = true;
  unsigned threads = 0;          // for the CoR precompute; 0 = hardware concurrency
};

}  // namespace volskin
