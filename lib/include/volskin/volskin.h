// Every public header of volskin (docs/LIBRARY.md): load a character
// (gltf.h), bake it (bake.h: frames to a FrameSink or to a callback, the report
// as a value), diff bakes, plan and merge farm bakes. Errors are all
// volskin::Error (errors.h).
#pragma once

#include "volskin/version.h"

#include "volskin/bake.h"
#include "volskin/bake_options.h"
#include "volskin/baker.h"
#include "volskin/character.h"
#include "volskin/clip_list.h"
#include "volskin/clips_rig.h"
#include "volskin/correction.h"
#include "volskin/diff.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/frame_evaluator.h"
#include "volskin/frame_sink.h"
#include "volskin/gltf.h"
#include "volskin/html_report.h"
#include "volskin/info.h"
#include "volskin/math.h"
#include "volskin/option_names.h"
#include "volskin/pose.h"
#include "volskin/report.h"
#include "volskin/skinning.h"
#include "volskin/topology.h"
