#pragma once
/// @file yolo_labels.h
/// YOLO label files (`<stem>.txt` beside `<stem>.png|jpg`), one object per line, coordinates
/// normalised to the image:
/// - box lines, 5 fields: `class cx cy w h`;
/// - polygon lines (YOLO segmentation, e.g. Roboflow / Ultralytics exports), an odd number of at
///   least 7 fields: `class x1 y1 x2 y2 ... xn yn` (n >= 3); the polygon's bounding box, clipped
///   to the image, becomes the label's box.
/// Anything else (another field count, a token that is not a number, a class that is not a whole
/// number >= 0, a non-finite value, an empty box) is malformed: skipped and counted, never an
/// error, so one bad line does not lose a file.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cotton_rover {
namespace perception {

/// One label: its class and its box, normalised to the image (x, y = top-left corner).
struct YoloLabel {
  int class_id = 0;
  cv::Rect2d box;        ///< normalised [0..1] for well-formed labels (boxes are not clipped)
  bool polygon = false;  ///< it came from a polygon line
};

/// What one line is.
enum class YoloLineKind {
  kEmpty,      ///< blank or only whitespace
  kBox,        ///< `class cx cy w h`
  kPolygon,    ///< `class x1 y1 ... xn yn`, n >= 3
  kMalformed,  ///< anything else
};

/// Parse one line; `out` is set for kBox and kPolygon only.
YoloLineKind parseYoloLabelLine(const std::string& line, YoloLabel& out);

/// The labels of one file and what was skipped.
struct YoloLabelFile {
  std::vector<YoloLabel> labels;
  int boxes = 0;                ///< box lines read
  int polygons = 0;             ///< polygon lines read
  int malformed = 0;            ///< lines skipped
  int first_malformed_line = 0; ///< 1-based line number of the first skipped line (0 = none)
};

/// Parse the text of a label file.
YoloLabelFile parseYoloLabels(const std::string& text);

/// Read a label file; false when it cannot be opened (an image without labels: no object).
bool readYoloLabelFile(const std::string& path, YoloLabelFile& out);

/// A normalised box in pixels of an image of `size`.
cv::Rect2d toPixels(const cv::Rect2d& normalised, cv::Size size);

}  // namespace perception
}  // namespace cotton_rover
