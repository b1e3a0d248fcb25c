// volskin's result structs as Python dicts (report rows, components, diffs, summaries).
#pragma once

#include <pybind11/pybind11.h>

#include "volskin/bake.h"
#include "volskin/diff.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace volskin_py {

/// The report row as volume.csv's columns (NaN where the CSV has an empty field).
pybind11::dict row_dict(const volskin::FrameRow& row);
pybind11::dict component_row_dict(const volskin::ComponentRow& row);
pybind11::dict component_dict(const volskin::Component& c);
pybind11::dict summary_dict(const volskin::BakeSummary& s);
pybind11::dict diff_dict(const volskin::DiffResult& r);

}  // namespace volskin_py
