// core/frame_list: frame indices in messages as runs.
#include <doctest/doctest.h>

#include "core/frame_list.h"

using volskin::frame_list;

TEST_CASE("frame_list: one frame, runs and single frames, in the order given") {
  CHECK(frame_list({4}) == "frame 4");
  CHECK(frame_list({3, 7, 8, 9, 12}) == "frames 3, 7-9, 12");
  CHECK(frame_list({0, 1}) == "frames 0-1");
  CHECK(frame_list({5, 7}) == "frames 5, 7");
}

TEST_CASE("frame_list: after 8 runs the rest is '...'") {
  CHECK(frame_list({0, 2, 4, 6, 8, 10, 12, 14}) == "frames 0, 2, 4, 6, 8, 10, 12, 14");
  CHECK(frame_list({0, 2, 4, 6, 8, 10, 12, 14, 16}) == "frames 0, 2, 4, 6, 8, 10, 12, 14, ...");
  // A long run counts once.
  CHECK(frame_list({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}) == "frames 0-10");
}
