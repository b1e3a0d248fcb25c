// What the bake page shows, gathered from the bake folder (its report, its
// frames read back as volskin diff reads them) and, when given, the input
// character (plain LBS: a bake folder holds only the corrected shapes).
#pragma once

#include <string>
#include <vector>

#include "report_html/html_page.h"
#include "volskin/html_report.h"
#include "volskin/report.h"

namespace volskin {

struct PartSeries {
  std::string label;
  std::vector<double> plain, corrected;  // drift per report row (NaN: none)
};

struct BakeData {
  std::vector<FrameRow> rows;       // volume.csv
  bool has_quality = false;         // its quality columns (bake --quality), in rows[k].quality
  std::vector<double> plain_drift;  // plain LBS per row; empty without the character
  std::vector<PartSeries> parts;    // per closed part; empty without the character
  std::string geometry;             // what the frames are ("OBJ frames", "rig replayed ..."), empty: none
  std::string plain_note;           // why there is no plain LBS, when there is none
  ViewerData viewer;
};

/// Reads and evaluates what the page needs. Throws InputError as volskin diff would.
BakeData gather_bake_data(const BakeReportInput& input);

/// The quality columns of the report at `path` (by name; absent: false) into `rows`, by row.
bool read_quality_columns(const std::string& path, std::vector<FrameRow>& rows);

}  // namespace volskin
