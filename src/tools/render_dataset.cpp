// render_dataset: boll-detector training / evaluation images from the field simulator, no ROS.
// Every image is a new field (plants, leaves, bolls, soil texture, pixel noise) seen from a new
// rover pose under new lighting, all drawn from --seed, so a held-out seed is a genuinely new
// field.  Writes YOLO labels of the left camera (docs/detection_training.md, labelling rule).
//
//   render_dataset --out DIR --count N --seed S [--scenario FILE] [--stereo]
//       [--width W --height H] [--min-visible F] [--min-size PX] [--max-overlap IOU]
//       [--see-through-bolls] [--visibility] [--meta]
//
// DIR/images/<stem>.png   left image (BGR PNG)
// DIR/labels/<stem>.txt   one line per labelled boll: "0 cx cy w h", normalised to the image
// DIR/ignore/<stem>.txt   every other open boll in view (box >= 2 px): the evaluation's "difficult"
//                         boxes, a detection on one is neither right nor wrong
// DIR/right/<stem>.png    right image (--stereo)
// DIR/visibility/<stem>.txt  every open boll in view: "0 cx cy w h share labelled" with the
//                         visible share of its in-frame disc (--visibility; soft training targets)
// DIR/meta/<stem>.txt     every boll in view: state, visibility, boxes, depth, labelled (--meta)
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "tool_common.h"
#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/rng.h"
#include "cotton_rover/sim/scenario_file.h"
#include "cotton_rover/sim/sensors.h"
#include "cotton_rover/sim/world.h"

namespace cs = cotton_rover::sim;

namespace {

using cotton_rover::tools::exists;
using cotton_rover::tools::defaultFile;

/// Command line.
struct Options {
  std::string out;
  int count = 0;
  long long seed = -1;
  std::string scenario;
  bool stereo = false;
  int width = 0, height = 0;  // 0 = the scenario's camera size
  double min_visible = 0.4;   // labelling rule: visible fraction of the boll's disc
  double min_size = 6.0;      // labelling rule: visible box side [px at 1280 px image width]
  double max_overlap = 0.45;  // labelling rule: IoU with a nearer labelled box
  bool see_through = false;   // labelling rule: nearer open bolls do not count as hiding
  bool meta = false;
  bool visibility = false;
};

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "render_dataset: " << error << "\n";
  std::cerr
      << "usage: render_dataset --out DIR --count N --seed S [--scenario FILE] [--stereo]\n"
         "           [--width W --height H] [--min-visible F] [--min-size PX]\n"
         "           [--max-overlap IOU] [--see-through-bolls] [--visibility] [--meta]\n"
         "  --out         output directory (images/, labels/, ignore/, right/ with --stereo)\n"
         "  --count       number of images (1..1000000)\n"
         "  --seed        dataset seed (0..2^31-1): same seed, same images\n"
         "  --scenario    simulator scenario whose field and camera are varied\n"
         "                (default config/scenarios/paper_picking.yaml)\n"
         "  --stereo      also write the right image\n"
         "  --width/--height  image size (default: the scenario's, 1280x720); the focal length\n"
         "                scales with the width so the field of view stays the ZED's\n"
         "  labelling rule (docs/detection_training.md): an open boll is labelled, with the box\n"
         "  of its visible part, when\n"
         "  --min-visible at least this share of its disc inside the image is visible (not\n"
         "                hidden by leaves or nearer bolls; default 0.4)\n"
         "  --min-size    its box is at least this many px on each side at 1280 px width\n"
         "                (scaled with the width; default 6)\n"
         "  --max-overlap and no nearer labelled box overlaps it by more than this IoU\n"
         "                (default 0.45, the detector's NMS threshold)\n"
         "  --see-through-bolls  nearer open bolls do not count as hiding: a boll behind one is\n"
         "                measured and boxed as if it were not there (its box runs under it)\n"
         "  --visibility  write visibility/<stem>.txt: every open boll in view, \"0 cx cy w h\n"
         "                share labelled\" (share: visible share of its in-frame disc)\n"
         "  --meta        write meta/<stem>.txt: every boll in view, labelled or not\n";
  return 2;
}

bool makeDir(const std::string& d) {
  if (exists(d)) return true;
  return mkdir(d.c_str(), 0755) == 0;
}

bool parseNumber(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && !s.empty() && std::isfinite(v);
}

bool parse(int argc, char** argv, Options& o, std::string& error) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](double& v, double lo, double hi) {
      if (i + 1 >= argc) {
        error = a + " needs a value";
        return false;
      }
      const std::string s = argv[++i];
      if (!parseNumber(s, v) || v < lo || v > hi) {
        std::ostringstream m;
        m << a << " = " << s << " is outside [" << lo << ", " << hi << "]";
        error = m.str();
        return false;
      }
      return true;
    };
    double v = 0.0;
    if (a == "--out" && i + 1 < argc) {
      o.out = argv[++i];
    } else if (a == "--scenario" && i + 1 < argc) {
      o.scenario = argv[++i];
    } else if (a == "--stereo") {
      o.stereo = true;
    } else if (a == "--meta") {
      o.meta = true;
    } else if (a == "--visibility") {
      o.visibility = true;
    } else if (a == "--count") {
      if (!value(v, 1, 1e6)) return false;
      if (v != std::floor(v)) return error = "--count must be a whole number", false;
      o.count = static_cast<int>(v);
    } else if (a == "--seed") {
      if (!value(v, 0, 2147483647.0)) return false;
      if (v != std::floor(v)) return error = "--seed must be a whole number", false;
      o.seed = static_cast<long long>(v);
    } else if (a == "--width") {
      if (!value(v, 16, 4416)) return false;
      o.width = static_cast<int>(v);
    } else if (a == "--height") {
      if (!value(v, 16, 2484)) return false;
      o.height = static_cast<int>(v);
    } else if (a == "--min-visible") {
      if (!value(v, 0.0, 1.0)) return false;
      o.min_visible = v;
    } else if (a == "--min-size") {
      if (!value(v, 0.0, 1000.0)) return false;
      o.min_size = v;
    } else if (a == "--max-overlap") {
      if (!value(v, 0.0, 1.0)) return false;
      o.max_overlap = v;
    } else if (a == "--see-through-bolls") {
      o.see_through = true;
    } else {
      error = "unknown or incomplete argument " + a;
      return false;
    }
  }
  if (o.out.empty()) error = "--out is required";
  else if (o.count <= 0) error = "--count is required";
  else if (o.seed < 0) error = "--seed is required";
  else if ((o.width > 0) != (o.height > 0)) error = "--width and --height go together";
  return error.empty();
}

/// What varies per image, drawn from the image's own random stream.
struct ImageSetup {
  cs::FieldParams field;
  cs::CameraParams camera;
  uint64_t field_seed = 0, camera_seed = 0, noise_seed = 0;
  double noise = 0.0;          // [grey levels] pixel noise std, added here (see addNoise)
  int rover_row = 0;           // row the rover straddles
  double along = 0.0;          // camera nadir along that row [m from its start]
  double lateral = 0.0;        // [m] left of the row centre
  double yaw_offset = 0.0;     // [rad] relative to the row heading
};

/// Draw one image's setup around the scenario's field and camera.
ImageSetup drawSetup(const cs::WorldParams& world, const Options& o, long long seed, int index) {
  cs::Rng rng(static_cast<uint64_t>(seed) * 0x100000001B3ULL + static_cast<uint64_t>(index), 0xB011);
  ImageSetup s;
  s.field = world.field;
  s.camera = world.camera;
  cs::FieldParams& f = s.field;
  const double base_height = world.field.plant_height;
  const double base_bolls = world.field.bolls_per_plant;
  const double base_diameter = world.field.boll_diameter;
  // One to three rows: the rover over one, the neighbours at the row spacing in view.
  f.row_count = 1 + static_cast<int>(rng.uniform(0.0, 3.0));
  s.rover_row = static_cast<int>(rng.uniform(0.0, f.row_count));
  f.row_length = std::max(3.0, world.field.row_length);
  f.row_heading = rng.uniform(-M_PI, M_PI);
  f.row_start = {rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0)};
  f.plant_height = std::clamp(base_height * rng.uniform(0.75, 1.2), 0.5, 1.5);
  f.plant_height_std = rng.uniform(0.03, 0.15);
  f.leaves_per_plant = static_cast<int>(rng.uniform(10.0, 24.0));
  f.leaf_size = world.field.leaf_size * rng.uniform(0.8, 1.2);
  f.canopy_radius = world.field.canopy_radius * rng.uniform(0.8, 1.2);
  f.plant_spacing = world.field.plant_spacing * rng.uniform(0.8, 1.25);
  f.bolls_per_plant = std::max(0.5, base_bolls * rng.uniform(0.4, 1.5));
  f.boll_diameter = base_diameter * rng.uniform(0.8, 1.2);
  f.boll_diameter_std = world.field.boll_diameter_std * rng.uniform(0.5, 1.5);
  f.open_fraction = rng.uniform(0.6, 1.0);
  f.boll_lateral_std = world.field.boll_lateral_std * rng.uniform(0.8, 1.3);
  f.terrain.amplitude = world.field.terrain.amplitude * rng.uniform(0.0, 1.5);
  s.field_seed = rng.next() >> 1;
  s.camera_seed = rng.next() >> 1;
  s.noise_seed = rng.next() >> 1;
  // Rover pose: anywhere along the row (ends included), +-0.15 m across, +-0.1 rad yaw.
  s.along = rng.uniform(-0.3, f.row_length + 0.3);
  s.lateral = rng.uniform(-0.15, 0.15);
  s.yaw_offset = rng.uniform(-0.1, 0.1);
  // Lighting and exposure.
  cs::CameraParams& c = s.camera;
  c.lighting = rng.bernoulli(0.5) ? "sun" : "cloud";
  c.sun_azimuth = rng.uniform(-M_PI, M_PI);
  c.sun_elevation = rng.uniform(0.35, 1.45);
  c.exposure = rng.uniform(0.7, 1.3);
  s.noise = rng.uniform(0.5, 6.0);
  c.noise = 0.0;  // the renderer's pre-drawn noise costs ~90 ms per renderer: added below instead
  c.labels = true;
  if (o.width > 0) {
    const double k = static_cast<double>(o.width) / world.camera.width;
    c.width = o.width;
    c.height = o.height;
    c.fx = world.camera.fx * k;
    c.fy = world.camera.fy * k;
    c.cx = 0.5 * o.width;
    c.cy = 0.5 * o.height;
  }
  return s;
}

/// Base pose over the chosen row with the camera's nadir at `along`, on the terrain.
Eigen::Isometry3d basePose(const cs::Field& field, const ImageSetup& s) {
  const Eigen::Vector2d dir = field.rowDirection(), left = field.rowLeft();
  const double yaw = field.params().row_heading + s.yaw_offset;
  const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d nadir = field.rowStart(s.rover_row) + dir * s.along + left * s.lateral;
  const Eigen::Vector2d base = nadir - fwd * s.camera.position[0];
  double roll = 0.0, pitch = 0.0;
  field.attitude(base.x(), base.y(), yaw, roll, pitch);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = cs::rotationFromRpy(roll, pitch, yaw);
  t.translation() = Eigen::Vector3d(base.x(), base.y(), field.height(base.x(), base.y()));
  return t;
}

/// Pixels of a boll's disc (its full projected circle) that fall inside a W x H image.
double discAreaInFrame(const cv::Rect2d& disc, int W, int H) {
  const double r = 0.5 * disc.width, cx = disc.x + r, cy = disc.y + r;
  if (!(r > 0.0) || !std::isfinite(cx) || !std::isfinite(cy)) return 0.0;
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - r)));
  const int y1 = std::min(H - 1, static_cast<int>(std::ceil(cy + r)));
  double area = 0.0;
  for (int y = y0; y <= y1; ++y) {
    const double dy = y + 0.5 - cy, h2 = r * r - dy * dy;
    if (h2 <= 0.0) continue;
    const double h = std::sqrt(h2);
    area += std::max(0.0, std::min<double>(W, cx + h) - std::max(0.0, cx - h));
  }
  return area;
}

/// One boll in view and what the labelling rule makes of it.
struct Candidate {
  cs::BollLabel label;      ///< the renderer's (visible_* counts every occluder)
  double visible = 0.0;     ///< share of its in-frame disc not hidden by the occluders counted
  cv::Rect box;             ///< bounding box of those pixels: the label box
  bool keep = false;
};

/// Discs (full circles) of two labels overlap.
bool discsOverlap(const cs::BollLabel& a, const cs::BollLabel& b) {
  const double ra = 0.5 * a.box.width, rb = 0.5 * b.box.width;
  const double dx = (a.box.x + ra) - (b.box.x + rb), dy = (a.box.y + ra) - (b.box.y + rb);
  return dx * dx + dy * dy < (ra + rb) * (ra + rb);
}

/// Visibility and box of every candidate: the renderer's (every occluder counts), or with
/// `see_through` leaf-only for an open boll lying behind a nearer open boll: it is rendered again
/// alone (with every leaf and closed boll), so the nearer boll's lint does not hide it.  The
/// in-frame correction comes later (applyRule).
void measureVisibility(const cs::Field& field, const cs::StereoRenderer& renderer,
                       const Eigen::Isometry3d& optical_in_map, bool see_through,
                       std::vector<Candidate>& cands) {
  for (Candidate& c : cands) {
    c.visible = c.label.visible_fraction;
    c.box = c.label.visible_box;
  }
  if (!see_through) return;
  std::vector<uint32_t> redo;
  for (const Candidate& c : cands) {
    if (c.label.state != cs::BollState::kOpen) continue;
    for (const Candidate& o : cands)
      if (&o != &c && o.label.state == cs::BollState::kOpen && o.label.depth < c.label.depth &&
          discsOverlap(o.label, c.label)) {
        redo.push_back(c.label.boll_id);
        break;
      }
  }
  if (redo.empty()) return;
  cv::Mat scratch;
  for (const uint32_t id : redo) {
    // The scene with this open boll and the closed ones only.
    std::vector<cs::Plant> plants = field.plants();
    std::vector<cs::Boll> bolls;
    for (cs::Plant& p : plants) {
      const int begin = static_cast<int>(bolls.size());
      for (int i = p.boll_begin; i < p.boll_end; ++i) {
        const cs::Boll& b = field.bolls()[i];
        if (b.id == id || b.state == cs::BollState::kClosed) bolls.push_back(b);
      }
      p.boll_begin = begin;
      p.boll_end = static_cast<int>(bolls.size());
    }
    cs::Field alone = field;
    alone.setScene(std::move(plants), field.leaves(), std::move(bolls));
    std::vector<cs::BollLabel> labels;
    renderer.renderView(alone, optical_in_map, 0, scratch, &labels);
    for (Candidate& c : cands) {
      if (c.label.boll_id != id) continue;
      c.visible = 0.0;
      c.box = cv::Rect();
      for (const cs::BollLabel& l : labels)
        if (l.boll_id == id) {
          c.visible = l.visible_fraction;
          c.box = l.visible_box;
        }
    }
  }
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = static_cast<double>(a.area()) + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

/// The labelling rule (docs/detection_training.md).  An open boll is labelled when
///  - at least `min_visible` of the part of its disc inside the image is visible (not hidden by
///    leaves or nearer bolls): a boll cut by the image border but otherwise in plain view is
///    fully visible;
///  - that part's bounding box (the label box) is at least `min_px` on each side;
///  - no nearer labelled boll's box overlaps its box by IoU > `max_overlap` (a detector's
///    non-maximum suppression keeps only one of two such boxes).
void applyRule(std::vector<Candidate>& cands, int W, int H, double min_visible, double min_px,
               double max_overlap) {
  std::vector<Candidate*> order;
  for (Candidate& c : cands) {
    const double r = 0.5 * c.label.box.width;
    const double in_frame = discAreaInFrame(c.label.box, W, H);
    c.visible = in_frame > 0.0 ? std::min(1.0, c.visible * M_PI * r * r / in_frame) : 0.0;
    c.keep = c.label.state == cs::BollState::kOpen && c.visible >= min_visible && c.box.width >= min_px &&
             c.box.height >= min_px;
    order.push_back(&c);
  }
  std::sort(order.begin(), order.end(),
            [](const Candidate* a, const Candidate* b) { return a->label.depth < b->label.depth; });
  for (size_t i = 0; i < order.size(); ++i) {
    if (!order[i]->keep) continue;
    for (size_t j = 0; j < i; ++j)
      if (order[j]->keep && iou(order[j]->box, order[i]->box) > max_overlap) {
        order[i]->keep = false;
        break;
      }
  }
}

/// Pixel noise as the renderer's (rounded Gaussian per pixel and channel, saturated), drawn with
/// OpenCV's fast generator: each image needs its own renderer, whose noise table is slow to draw.
void addNoise(cv::Mat& image, double stddev, uint64_t seed) {
  if (!(stddev > 0.0)) return;
  cv::RNG rng(seed | 1);
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, stddev);
  cv::Mat sum;
  cv::add(image, noise, sum, cv::noArray(), CV_16SC3);
  sum.convertTo(image, CV_8UC3);
}

std::string stemOf(long long seed, int index) {
  std::ostringstream s;
  s << "s" << seed << "_" << std::setw(5) << std::setfill('0') << index;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string error;
  if (!parse(argc, argv, o, error)) return usage(error);
  if (o.scenario.empty()) o.scenario = defaultFile("config/scenarios/paper_picking.yaml");

  cs::WorldParams world;
  try {
    const auto errors = cs::loadScenarioFile(o.scenario, world);
    if (!errors.empty()) {
      for (const auto& e : errors) std::cerr << "render_dataset: " << e << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "render_dataset: " << o.scenario << ": " << e.what() << "\n";
    return 1;
  }
  for (const std::string& d : {o.out, o.out + "/images", o.out + "/labels", o.out + "/ignore"}) {
    if (!makeDir(d)) {
      std::cerr << "render_dataset: cannot create " << d << "\n";
      return 1;
    }
  }
  if (o.stereo && !makeDir(o.out + "/right")) return std::cerr << "render_dataset: cannot create right/\n", 1;
  if (o.meta && !makeDir(o.out + "/meta")) return std::cerr << "render_dataset: cannot create meta/\n", 1;
  if (o.visibility && !makeDir(o.out + "/visibility"))
    return std::cerr << "render_dataset: cannot create visibility/\n", 1;

  const auto t0 = std::chrono::steady_clock::now();  // tool progress report only
  long total_labels = 0, total_open = 0, total_closed = 0, min_labels = 1 << 30, max_labels = 0;
  long sun = 0;
  // Noisy images barely compress: Huffman-only is the fastest PNG that still halves the size.
  const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                             cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY};
  for (int i = 0; i < o.count; ++i) {
    const ImageSetup s = drawSetup(world, o, o.seed, i);
    const auto param_errors = s.camera.validate();
    if (!param_errors.empty()) {
      for (const auto& e : param_errors) std::cerr << "render_dataset: camera/" << e << "\n";
      return 1;
    }
    const cs::Field field(s.field, {}, {}, s.field_seed);
    const cs::StereoRenderer renderer(s.camera, s.camera_seed);
    const Eigen::Isometry3d base = basePose(field, s);
    cv::Mat left, right;
    std::vector<cs::BollLabel> labels;
    const Eigen::Isometry3d left_in_map = base * cs::opticalInBase(s.camera, false);
    const Eigen::Vector3d eye = left_in_map.translation();  // both views draw the same lint surface
    renderer.renderView(field, left_in_map, 2 * static_cast<uint64_t>(i), left, &labels, &eye);
    if (o.stereo)
      renderer.renderView(field, base * cs::opticalInBase(s.camera, true), 2 * static_cast<uint64_t>(i) + 1,
                          right, nullptr, &eye);
    addNoise(left, s.noise, s.noise_seed);
    if (o.stereo) addNoise(right, s.noise, s.noise_seed ^ 0x5A5A5A5AULL);
    const std::string stem = stemOf(o.seed, i);
    const int W = s.camera.width, H = s.camera.height;
    std::vector<Candidate> cands(labels.size());
    for (size_t k = 0; k < labels.size(); ++k) cands[k].label = labels[k];
    measureVisibility(field, renderer, left_in_map, o.see_through, cands);
    applyRule(cands, W, H, o.min_visible, o.min_size * W / 1280.0, o.max_overlap);
    std::ofstream lab(o.out + "/labels/" + stem + ".txt");
    std::ofstream ign(o.out + "/ignore/" + stem + ".txt");
    std::ofstream meta, vis;
    if (o.visibility) {
      vis.open(o.out + "/visibility/" + stem + ".txt");
      vis << std::fixed << std::setprecision(6);
    }
    if (o.meta) {
      meta.open(o.out + "/meta/" + stem + ".txt");
      meta << "# id state(0 closed,1 open) labelled visible_fraction disc_x disc_y disc_w disc_h"
              " vis_x vis_y vis_w vis_h depth rule_visible box_x box_y box_w box_h\n";
    }
    long n = 0;
    lab << std::fixed << std::setprecision(6);
    ign << std::fixed << std::setprecision(6);
    for (const Candidate& c : cands) {
      const cs::BollLabel& b = c.label;
      if (b.state == cs::BollState::kOpen) ++total_open;
      else ++total_closed;
      if (o.meta)
        meta << b.boll_id << " " << static_cast<int>(b.state) << " " << c.keep << " " << b.visible_fraction << " "
             << b.box.x << " " << b.box.y << " " << b.box.width << " " << b.box.height << " " << b.visible_box.x
             << " " << b.visible_box.y << " " << b.visible_box.width << " " << b.visible_box.height << " "
             << b.depth << " " << c.visible << " " << c.box.x << " " << c.box.y << " " << c.box.width << " "
             << c.box.height << "\n";
      const cv::Rect& v = c.box;
      const double cx = (v.x + 0.5 * v.width) / W, cy = (v.y + 0.5 * v.height) / H;
      const double w = static_cast<double>(v.width) / W, h = static_cast<double>(v.height) / H;
      if (!(std::isfinite(cx) && std::isfinite(cy) && w > 0 && h > 0)) continue;
      if (o.visibility && b.state == cs::BollState::kOpen)
        vis << "0 " << cx << " " << cy << " " << w << " " << h << " " << c.visible << " " << c.keep << "\n";
      if (!c.keep) {
        // A real boll the rule does not require: finding it is not a false positive.
        if (b.state == cs::BollState::kOpen && v.width >= 2 && v.height >= 2)
          ign << "0 " << cx << " " << cy << " " << w << " " << h << "\n";
        continue;
      }
      lab << "0 " << cx << " " << cy << " " << w << " " << h << "\n";
      ++n;
    }
    if (!lab || !ign || !cv::imwrite(o.out + "/images/" + stem + ".png", left, png) ||
        (o.stereo && !cv::imwrite(o.out + "/right/" + stem + ".png", right, png))) {
      std::cerr << "render_dataset: cannot write " << stem << " in " << o.out << "\n";
      return 1;
    }
    total_labels += n;
    min_labels = std::min(min_labels, n);
    max_labels = std::max(max_labels, n);
    sun += s.camera.lighting == "sun";
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << std::fixed << std::setprecision(2) << "render_dataset: wrote " << o.count << " images ("
            << (o.stereo ? "stereo, " : "") << world.camera.width << "x" << world.camera.height
            << (o.width ? " scaled to " + std::to_string(o.width) + "x" + std::to_string(o.height) : std::string())
            << ") to " << o.out << " in " << secs << " s\n"
            << "  labelled open bolls: " << total_labels << " (" << static_cast<double>(total_labels) / o.count
            << " per image, min " << min_labels << ", max " << max_labels << ")\n"
            << "  bolls in view: " << total_open << " open, " << total_closed << " closed (not labelled); "
            << total_open - total_labels << " open bolls below the rule (visible share < " << o.min_visible
            << ", box < " << o.min_size << " px or overlap > " << o.max_overlap << ")\n"
            << "  lighting: " << sun << " sun, " << o.count - sun << " cloud; seed " << o.seed << "\n";
  return 0;
}
